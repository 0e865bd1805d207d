// `shearzone plot DIR`: figures of a run, drawn by scripts/plot_run.py with
// Debian's python3-matplotlib.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <memory>

#include "cli/commands.hpp"

#ifndef SHZ_SOURCE_DIR
#define SHZ_SOURCE_DIR "."
#endif

namespace shz::cli {

namespace {
std::string plot_script() {
  if (const char* env = std::getenv("SHEARZONE_SCRIPTS")) return std::string(env) + "/plot_run.py";
  return std::string(SHZ_SOURCE_DIR) + "/scripts/plot_run.py";
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}
}  // namespace

void add_plot_command(CLI::App& app, CommandRegistry& reg) {
  auto dir = std::make_shared<std::string>();
  CLI::App* c = app.add_subcommand("plot", "draw the figures of a run (PNG and PDF in DIR/figures)");
  c->add_option("dir", *dir, "run directory")->required();
  c->callback([dir, &reg]() {
    reg.action = [dir]() {
      const std::string script = plot_script();
      if (!std::filesystem::exists(script)) throw std::runtime_error("plot script not found: " + script);
      if (!std::filesystem::is_directory(*dir)) throw std::invalid_argument("plot: '" + *dir + "' is not a run directory");
      const std::string cmd = "/usr/bin/python3 " + shell_quote(script) + " " + shell_quote(*dir);
      const int rc = std::system(cmd.c_str());
      return WIFEXITED(rc) ? WEXITSTATUS(rc) : 1;
    };
  });
}

}  // namespace shz::cli
