// `shearzone analyze DIR` (run/reanalysis.hpp).
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "run/reanalysis.hpp"

namespace shz::cli {

namespace {
struct AnalyzeOptions {
  std::string dir;
  std::vector<std::string> sets;
};

int run_analyze(const AnalyzeOptions& o) {
  const run::Reanalysis r = run::reanalyze_run(o.dir, o.sets);
  if (r.blocks_dropped)
    std::cout << "analyze: the run's block errors (results.json 'blocks', blocks.csv) are dropped: they need every "
                 "sample of the window, and the run stored only some\n";
  std::cout << "analyze: " << r.samples << " samples; fields.csv, fields.h5, profile.csv and results.json updated in "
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
