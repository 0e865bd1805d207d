#include "run/reanalysis.hpp"

#include <algorithm>
#include <filesystem>

#include "analysis/coarse_grainer.hpp"
#include "analysis/snapshot_bundle.hpp"
#include "io/bundle_h5.hpp"
#include "io/config_loader.hpp"
#include "io/json_io.hpp"
#include "run/analysis_outputs.hpp"
#include "run/model.hpp"

namespace shz::run {

namespace fs = std::filesystem;

Reanalysis reanalyze_run(const std::string& path, const std::vector<std::string>& sets) {
  io::RunDirectory dir = io::RunDirectory::open(path);
  for (const std::string& s : sets)
    if (s.rfind("analysis.", 0) != 0)
      throw std::invalid_argument("analyze: only analysis.* keys may be changed (got --set " + s + ")");
  if (!fs::exists(dir.path("config.toml")) || !fs::exists(dir.path("results.json")))
    throw std::invalid_argument("analyze: '" + path + "' is not a finished shearzone run (no config.toml/results.json)");
  // It rewrites the run's fields and results: not while a run or another analyze writes them.
  dir = io::RunDirectory::open_for_writing(path, "shearzone analyze");
  const SimConfig cfg = io::load_config_file(dir.path("config.toml"), sets);
  const Model m = build_model(cfg);
  const nlohmann::json res = io::read_json(dir.path("results.json"));
  if (!res.contains("filling_height")) throw std::invalid_argument("analyze: the run has not finished its preparation");
  AnalysisContext ctx;
  ctx.omega = m.omega;
  ctx.filling_height = res["filling_height"].get<double>();
  ctx.split_radius = cfg.cell.split_radius;
  ctx.outer_radius = cfg.cell.outer_radius;
  ctx.inner_radius = m.cell.inner_radius;
  std::vector<fs::path> files;
  if (fs::exists(dir.path("samples")))
    for (const auto& e : fs::directory_iterator(dir.path("samples")))
      if (e.path().extension() == ".h5") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  if (files.empty())
    throw std::invalid_argument("analyze: no stored samples in '" + path + "/samples' (output.sample_snapshot_every = 0?)");
  AnalysisParams a = cfg.analysis;
  // Every stored sample inside the window is used; analysis.samples does not
  // apply (the samples were taken during the run).
  a.samples = static_cast<int>(files.size());
  CoarseGrainer cg(a, analysis_grid(a, ctx, m.cell.wedge.angle));
  Snapshot last;
  Reanalysis out;
  for (const fs::path& f : files) {
    Snapshot s = snapshot_from_bundle(io::read_bundle_h5(f.string()));
    if (s.lambda < a.lambda_window_begin || s.lambda > a.lambda_window_end) continue;
    cg.accumulate(s);
    ++out.samples;
    last = std::move(s);
  }
  if (out.samples == 0) throw std::invalid_argument("analyze: no stored sample lies in analysis.lambda_window");
  // Segregation describes the end of the run: take it from the final VTU-time
  // state when the run finished, i.e. keep the run's own segregation entry.
  nlohmann::json patch = write_analysis_outputs(dir, cg, ctx, last.particles);
  patch.erase("segregation");
  // The blocks need every sample of the window, which only the run had; their
  // errors belong to the run's own settings, so they go rather than mislead.
  nlohmann::json stale = io::read_json(dir.path("results.json"));
  if (stale.contains("blocks")) {
    stale.erase("blocks");
    if (stale.contains("shear_band") && stale["shear_band"].is_object()) {
      stale["shear_band"].erase("W_block_err");
      stale["shear_band"].erase("R_c_block_err");
    }
    if (stale.contains("friction") && stale["friction"].is_object()) stale["friction"].erase("mu_block_err");
    io::write_json_atomic(dir.path("results.json"), stale);
    fs::remove(dir.path("blocks.csv"));
    fs::remove(dir.path("block_profiles.csv"));
    out.blocks_dropped = true;
  }
  io::merge_into_results(dir.path("results.json"), patch);
  return out;
}

}  // namespace shz::run
