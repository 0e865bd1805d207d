// `shearzone analyze DIR`: recompute the coarse-grained fields and fits from
// the samples a run stored (samples/*.h5), optionally with other analysis.*
// settings. With the run's own settings it reproduces the on-the-fly results.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>

#include "analysis/coarse_grainer.hpp"
#include "analysis/snapshot_bundle.hpp"
#include "cli/analysis_outputs.hpp"
#include "cli/commands.hpp"
#include "cli/model.hpp"
#include "cli/simulation.hpp"
#include "io/bundle_h5.hpp"
#include "io/config_loader.hpp"
#include "io/json_io.hpp"

namespace shz::cli {

namespace {
namespace fs = std::filesystem;

struct AnalyzeOptions {
  std::string dir;
  std::vector<std::string> sets;
};

int run_analyze(const AnalyzeOptions& o) {
  io::RunDirectory dir = io::RunDirectory::open(o.dir);
  for (const std::string& s : o.sets)
    if (s.rfind("analysis.", 0) != 0)
      throw std::invalid_argument("analyze: only analysis.* keys may be changed (got --set " + s + ")");
  if (!fs::exists(dir.path("config.toml")) || !fs::exists(dir.path("results.json")))
    throw std::invalid_argument("analyze: '" + o.dir + "' is not a finished shearzone run (no config.toml/results.json)");
  // It rewrites the run's fields and results: not while a run or another analyze writes them.
  dir = io::RunDirectory::open_for_writing(o.dir, "shearzone analyze");
  const SimConfig cfg = io::load_config_file(dir.path("config.toml"), o.sets);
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
    throw std::invalid_argument("analyze: no stored samples in '" + o.dir + "/samples' (output.sample_snapshot_every = 0?)");
  AnalysisParams a = cfg.analysis;
  // Every stored sample inside the window is used; analysis.samples does not
  // apply (the samples were taken during the run).
  a.samples = static_cast<int>(files.size());
  CoarseGrainer cg(a, analysis_grid(a, ctx, m.cell.wedge.angle));
  Snapshot last;
  long used = 0;
  for (const fs::path& f : files) {
    Snapshot s = snapshot_from_bundle(io::read_bundle_h5(f.string()));
    if (s.lambda < a.lambda_window_begin || s.lambda > a.lambda_window_end) continue;
    cg.accumulate(s);
    ++used;
    last = std::move(s);
  }
  if (used == 0) throw std::invalid_argument("analyze: no stored sample lies in analysis.lambda_window");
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
    std::cout << "analyze: the run's block errors (results.json 'blocks', blocks.csv) are dropped: they need every "
                 "sample of the window, and the run stored only some\n";
    std::filesystem::remove(dir.path("blocks.csv"));
    std::filesystem::remove(dir.path("block_profiles.csv"));
  }
  io::merge_into_results(dir.path("results.json"), patch);
  std::cout << "analyze: " << used << " samples; fields.csv, fields.h5, profile.csv and results.json updated in "
            << o.dir << "\n";
  return 0;
}
}  // namespace

void add_analyze_command(CLI::App& app, CommandRegistry& reg) {
  auto o = std::make_shared<AnalyzeOptions>();
  CLI::App* c = app.add_subcommand("analyze", "recompute fields and fits from a run's stored samples");
  c->add_option("dir", o->dir, "run directory")->required();
  c->add_option("--set", o->sets, "change an analysis.* key, e.g. analysis.width=2mm");
  c->callback([o, &reg]() { reg.action = [o]() { return run_analyze(*o); }; });
}

}  // namespace shz::cli
