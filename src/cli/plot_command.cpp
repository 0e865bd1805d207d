// `shearzone plot DIR`: figures of a run, drawn by scripts/plot_run.py with
// Debian's python3-matplotlib.
#include <filesystem>
#include <memory>

#include "cli/commands.hpp"
#include "io/python_script.hpp"

namespace shz::cli {

void add_plot_command(CLI::App& app, CommandRegistry& reg) {
  auto dir = std::make_shared<std::string>();
  CLI::App* c = app.add_subcommand("plot", "draw the figures of a run (PNG and PDF in DIR/figures)");
  c->add_option("dir", *dir, "run directory")->required();
  c->callback([dir, &reg]() {
    reg.action = [dir]() {
      const std::string script = io::script_path("plot_run.py");
      if (!std::filesystem::exists(script)) throw std::runtime_error("plot script not found: " + script);
      if (!std::filesystem::is_directory(*dir)) throw std::invalid_argument("plot: '" + *dir + "' is not a run directory");
      return io::run_python_script(script, *dir);
    };
  });
}

}  // namespace shz::cli
