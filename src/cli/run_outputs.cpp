#include "cli/run_outputs.hpp"

#include <cmath>

#include "cli/snapshot_builder.hpp"
#include "io/atomic_file.hpp"
#include "io/config_loader.hpp"
#include "io/json_io.hpp"

namespace shz::cli {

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
  const Particles& p = e.particles();
  double sr[2] = {0, 0}, sz[2] = {0, 0};
  long n[2] = {0, 0};
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.motion[i] != static_cast<std::uint8_t>(Motion::Free)) continue;
    const int k = p.species[i] == 0 ? 0 : 1;
    sr[k] += std::sqrt(p.x[i].x * p.x[i].x + p.x[i].y * p.x[i].y);
    sz[k] += p.x[i].z;
    ++n[k];
  }
  auto mean = [](double s, long c) { return c > 0 ? s / c : std::nan(""); };
  ts_->row({e.time(), lambda, s.kinetic_energy, static_cast<double>(s.contacts), s.max_overlap_over_d, s.disk_torque,
            mean(sr[0], n[0]), mean(sz[0], n[0]), mean(sr[1], n[1]), mean(sz[1], n[1])});
}

void RunOutputs::snapshot(const Engine& e, double lambda) {
  dir_.ensure_subdir("snapshots");
  const std::string name = io::PvdCollection::snapshot_name(pvd_->next_index());
  std::vector<std::int64_t> ids;
  const ParticleSample s = particle_sample(e, &ids);
  io::write_particles_vtu(dir_.path(name), s, ids, e.time(), lambda);
  pvd_->add(e.time(), name);
}

long RunOutputs::steps_to_next_sample(long) const { return 1L << 40; }
void RunOutputs::maybe_sample(const Engine&, long, double) {}

void RunOutputs::merge_results(const nlohmann::json& patch) { io::merge_into_results(dir_.path("results.json"), patch); }

void RunOutputs::finish(const Engine& e, double lambda, nlohmann::json results) {
  if (pvd_->entries().empty() || pvd_->entries().back().timestep != e.time()) snapshot(e, lambda);
  merge_results(results);
}

void RunOutputs::save(DataBundle&) const {}
void RunOutputs::restore(const DataBundle&) {}

}  // namespace shz::cli
