#include "run/run_outputs.hpp"

#include <cmath>
#include <filesystem>

#include "analysis/sample_schedule.hpp"
#include "analysis/segregation.hpp"
#include "analysis/snapshot_bundle.hpp"
#include "io/atomic_file.hpp"
#include "io/bundle_h5.hpp"
#include "io/config_loader.hpp"
#include "io/json_io.hpp"
#include "run/snapshot_builder.hpp"

namespace shz::run {

void write_resolved_config(const io::RunDirectory& dir, const SimConfig& c) {
  io::write_file_atomic(dir.path("config.toml"), io::resolved_config_toml(c));
}

RunOutputs::RunOutputs(const Model& m, const io::RunDirectory& dir) : m_(m), dir_(dir) {}
RunOutputs::~RunOutputs() = default;

void RunOutputs::start(bool resume, double t_resume) {
  const std::string ts_path = dir_.path("timeseries.csv");
  if (resume) io::CsvWriter::truncate_rows_after(ts_path, t_resume);
  ts_ = std::make_unique<io::CsvWriter>(
      ts_path,
      std::vector<std::string>{"t[s]", "lambda[rad]", "kinetic_energy[J]", "contacts", "max_overlap_over_d",
                               "torque_disk[N m]", "mean_r_A[m]", "mean_z_A[m]", "mean_r_B[m]", "mean_z_B[m]"},
      resume ? io::CsvWriter::Mode::append : io::CsvWriter::Mode::truncate);
  pvd_ = std::make_unique<io::PvdCollection>(dir_.path("snapshots.pvd"));
  if (resume) pvd_->truncate_after(t_resume);
}

void RunOutputs::timeseries_row(const Engine& e, double lambda) {
  const EngineStats s = e.stats();
  const auto m = species_means(particle_sample(e));
  ts_->row({e.time(), lambda, s.kinetic_energy, static_cast<double>(s.contacts), s.max_overlap_over_d, s.disk_torque,
            m[0].mean_r, m[0].mean_z, m[1].mean_r, m[1].mean_z});
}

void RunOutputs::snapshot(const Engine& e, double lambda) {
  dir_.ensure_subdir("snapshots");
  const std::string name = io::PvdCollection::snapshot_name(pvd_->next_index());
  std::vector<std::int64_t> ids;
  const ParticleSample s = particle_sample(e, &ids);
  io::write_particles_vtu(dir_.path(name), s, ids, e.time(), lambda);
  pvd_->add(e.time(), name);
}

std::size_t RunOutputs::next_snapshot_index() const { return pvd_->next_index(); }

void RunOutputs::snapshot_piece(const Engine& e, double lambda, std::size_t index, int piece, int pieces) const {
  dir_.ensure_subdir("snapshots");
  std::vector<std::int64_t> ids;
  const ParticleSample all = particle_sample(e, &ids);
  const std::size_t n = all.size(), b = n * piece / pieces, end = n * (piece + 1) / pieces;
  auto slice = [&](const auto& v) { return std::vector(v.begin() + b, v.begin() + end); };
  ParticleSample s;
  s.x = slice(all.x);
  s.v = slice(all.v);
  s.w = slice(all.w);
  s.radius = slice(all.radius);
  s.mass = slice(all.mass);
  s.species = slice(all.species);
  s.fixed = slice(all.fixed);
  io::write_particles_vtu(dir_.path(io::PvdCollection::piece_name(index, piece)), s, slice(ids), e.time(), lambda);
}

void RunOutputs::add_pieced_snapshot(const Engine& e, std::size_t index, int pieces) {
  std::vector<std::string> names;  // relative to snapshots/, where the .pvtu is
  for (int k = 0; k < pieces; ++k)
    names.push_back(std::filesystem::path(io::PvdCollection::piece_name(index, k)).filename().string());
  const std::string name = io::PvdCollection::parallel_snapshot_name(index);
  io::write_particles_pvtu(dir_.path(name), names);
  pvd_->add(e.time(), name);
}

void RunOutputs::begin_shear(double filling_height) {
  ctx_.omega = m_.omega;
  ctx_.filling_height = filling_height;
  ctx_.split_radius = m_.config.cell.split_radius;
  ctx_.outer_radius = m_.config.cell.outer_radius;
  ctx_.inner_radius = m_.cell.inner_radius;
  const AnalysisParams& a = m_.config.analysis;
  const CgGrid grid = analysis_grid(a, ctx_, m_.cell.wedge.angle);
  cg_ = std::make_unique<CoarseGrainer>(a, grid);
  const int nb = resolved_blocks(a);
  if (nb > 1) {
    const WindowPlan blocks{a.lambda_window_begin, a.lambda_window_end - a.lambda_window_begin, a.samples,
                            a.samples / nb, nb};
    blocks_ = std::make_unique<WindowSeries>(blocks, a, grid, band_geometry(ctx_), true);
  }
  if (a.evolution_interval > 0) {
    const WindowPlan evo{0.0, a.evolution_interval, a.evolution_samples, a.evolution_samples, -1};
    evolution_ = std::make_unique<WindowSeries>(evo, a, grid, band_geometry(ctx_), false);
  }
}

// Samples are due at fixed lambdas (analysis/sample_schedule.hpp); the first
// step at or after each one takes it.
long RunOutputs::steps_to_next_sample(long shear_step) const {
  constexpr long kNever = 1L << 40;
  long next = kNever;
  auto at = [&](double lam) {
    if (!std::isfinite(lam)) return;
    const long target = static_cast<long>(std::ceil(lam / (std::abs(m_.omega) * m_.dt)));
    next = std::min(next, std::max(1L, target - shear_step));
  };
  if (cg_ && cg_->samples() < m_.config.analysis.samples) at(sample_lambda(m_.config.analysis, cg_->samples()));
  if (blocks_) at(blocks_->next_lambda());
  if (evolution_) at(evolution_->next_lambda());
  return next;
}

bool RunOutputs::wants_sample(double lambda) const {
  if (!cg_) return false;
  return sample_due(m_.config.analysis, cg_->samples(), lambda) || (blocks_ && blocks_->due(lambda)) ||
         (evolution_ && evolution_->due(lambda));
}

void RunOutputs::maybe_sample(const Engine& e, long, double lambda) {
  if (!wants_sample(lambda)) return;
  const bool main = sample_due(m_.config.analysis, cg_->samples(), lambda);
  const bool block = blocks_ && blocks_->due(lambda);
  const bool evo = evolution_ && evolution_->due(lambda);
  const Snapshot snap = make_snapshot(e, lambda);
  if (main) {
    const long k = m_.config.output.sample_snapshot_every;
    if (k > 0 && cg_->samples() % k == 0) {
      char name[64];
      std::snprintf(name, sizeof name, "samples/sample_%06ld.h5", cg_->samples());
      dir_.ensure_subdir("samples");
      io::write_bundle_h5(dir_.path(name), snapshot_to_bundle(snap));
    }
    cg_->accumulate(snap);
  }
  if (block) blocks_->accumulate(snap);
  if (evo && evolution_->accumulate(snap)) write_evolution();
}

// Rewritten whole after every window, so the file always holds exactly the
// windows of the state (a resumed run rewrites it from its checkpoint).
void RunOutputs::write_evolution() const {
  io::write_file_atomic(dir_.path("evolution.csv"), window_rows_csv(evolution_->windows()));
}

void RunOutputs::merge_results(const nlohmann::json& patch) { io::merge_into_results(dir_.path("results.json"), patch); }

bool RunOutputs::final_snapshot_due(const Engine& e) const {
  return pvd_->entries().empty() || pvd_->entries().back().timestep != e.time();
}

void RunOutputs::finish(const Engine& e, double lambda, nlohmann::json results) {
  if (final_snapshot_due(e)) snapshot(e, lambda);
  if (cg_) {
    results.update(write_analysis_outputs(dir_, *cg_, ctx_, particle_sample(e),
                                          blocks_ ? blocks_->windows() : std::vector<WindowSummary>{}));
    results["analysis"]["blocks"] = blocks_ ? blocks_->windows().size() : 0;
    results["analysis"]["evolution_interval"] = m_.config.analysis.evolution_interval;
    results["analysis"]["evolution_windows"] = evolution_ ? evolution_->windows().size() : 0;
  }
  if (evolution_) write_evolution();
  merge_results(results);
}

void RunOutputs::save(DataBundle& b) const {
  if (!cg_) return;
  b.insert_prefixed("cg", cg_->to_bundle());
  if (blocks_) b.insert_prefixed("cg_blocks", blocks_->to_bundle());
  if (evolution_) b.insert_prefixed("cg_evolution", evolution_->to_bundle());
  b.f64["outputs/context"] = {ctx_.omega, ctx_.filling_height, ctx_.split_radius, ctx_.outer_radius, ctx_.inner_radius};
}

void RunOutputs::restore(const DataBundle& b) {
  const DataBundle cg = b.extract_prefixed("cg");
  if (cg.empty()) return;
  cg_ = std::make_unique<CoarseGrainer>(CoarseGrainer::from_bundle(cg));
  const DataBundle blocks = b.extract_prefixed("cg_blocks");
  if (!blocks.empty()) blocks_ = std::make_unique<WindowSeries>(WindowSeries::from_bundle(blocks));
  const DataBundle evo = b.extract_prefixed("cg_evolution");
  if (!evo.empty()) {
    evolution_ = std::make_unique<WindowSeries>(WindowSeries::from_bundle(evo));
    write_evolution();
  }
  const auto& c = b.doubles("outputs/context");
  if (c.size() < 5) throw std::runtime_error("checkpoint: analysis context incomplete");
  ctx_ = {c[0], c[1], c[2], c[3], c[4]};
}

}  // namespace shz::run
