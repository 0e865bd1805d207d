// `shearzone study` (work in progress).
#include "cli/commands.hpp"

namespace shz::cli {
void add_study_command(CLI::App& app, CommandRegistry& reg) {
  app.add_subcommand("study", "run a parametric study (in progress)");
}
}  // namespace shz::cli
