#include "cli/app.hpp"

#include <CLI/CLI.hpp>
#include <iostream>

#include "cli/commands.hpp"
#include "io/config_loader.hpp"
#include "io/file_lock.hpp"
#include "io/source_version.hpp"
#include "parallel/communicator.hpp"
#include "run/simulation.hpp"

namespace shz::cli {

int main(int argc, char** argv) {
  CLI::App app{"shearzone: DEM of sheared granular mixtures in a split-bottom shear cell"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("shearzone 0.1.0 (source ") + io::source_version() + ")");
  CommandRegistry reg;
  add_run_commands(app, reg);
  add_info_command(app, reg);
  add_contact_command(app, reg);
  add_plot_command(app, reg);
  add_study_command(app, reg);
  add_analyze_command(app, reg);
  add_bench_command(app, reg);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : run::kExitBadInput;
  }
  // One case of a study on several ranks is the Slurm array's task with
  // [slurm] ranks > 1 (docs/cluster.md); the study's other modes are one process.
  const bool study_case = app.got_subcommand("study") && app.get_subcommand("study")->count("--case-index") > 0;
  const bool ranked = app.got_subcommand("run") || app.got_subcommand("resume") || app.got_subcommand("bench");
  if (parallel::size() > 1 && !ranked && !study_case) {
    std::cerr << "shearzone: error: only run, resume, bench and study --case-index run on several MPI ranks "
                 "(docs/mpi.md); "
                 "this is rank "
              << parallel::rank() << " of " << parallel::size() << "\n";
    return run::kExitBadInput;
  }
  try {
    return reg.run();
  } catch (const io::LockBusy& e) {  // another process owns the directory: nothing was done
    std::cerr << "shearzone: error: " << e.what() << "\n";
    return run::kExitBadInput;
  } catch (const io::ConfigError& e) {
    std::cerr << "shearzone: error: " << e.what() << "\n";
    return run::kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "shearzone: error: " << e.what() << "\n";
    return run::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "shearzone: error: " << e.what() << "\n";
    return run::kExitFailure;
  }
}

}  // namespace shz::cli
