// `shearzone run` and `shearzone resume`.
#include <memory>

#include "cli/commands.hpp"
#include "io/config_loader.hpp"
#include "run/simulation.hpp"

namespace shz::cli {

namespace {
struct RunOptions {
  std::string config;
  std::string out = "runs/quick";
  int threads = 0;
  std::vector<std::string> sets;
  bool force = false;
  bool quiet = false;
};
}  // namespace

void add_run_commands(CLI::App& app, CommandRegistry& reg) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* run = app.add_subcommand("run", "prepare and shear a cell (default config: the quick preset)");
  run->add_option("config", o->config, "TOML config file (default: the embedded quick preset)");
  run->add_option("--out,-o", o->out, "run directory")->capture_default_str();
  run->add_option("--threads,-t", o->threads, "OpenMP threads (0: run.threads, else all cores)");
  run->add_option("--set", o->sets, "override a config key: section.key=value (repeatable)");
  run->add_flag("--force", o->force, "overwrite an existing run directory's shearzone outputs");
  run->add_flag("--quiet,-q", o->quiet, "no live progress line");
  run->callback([o, &reg]() {
    reg.action = [o]() {
      const SimConfig c = config_or_quick_preset(o->config, o->sets);
      run::RunRequest r{o->out, o->threads, o->force, o->quiet};
      return run::run_simulation(c, r);
    };
  });

  auto ro = std::make_shared<RunOptions>();
  CLI::App* res = app.add_subcommand("resume", "continue a run from its newest valid checkpoint");
  res->add_option("dir", ro->out, "run directory")->required();
  res->add_option("--threads,-t", ro->threads, "OpenMP threads");
  res->add_option("--set", ro->sets, "change a resume-safe key (run.lambda_end, run.threads, checkpoint.*)");
  res->add_flag("--quiet,-q", ro->quiet, "no live progress line");
  res->callback([ro, &reg]() {
    reg.action = [ro]() {
      run::RunRequest r{ro->out, ro->threads, false, ro->quiet};
      return run::resume_simulation(ro->out, ro->sets, r);
    };
  });
}

}  // namespace shz::cli
