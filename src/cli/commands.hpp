#pragma once
// Each command registers its CLI11 subcommand and the action to run once the
// command line parsed; the action runs outside CLI11 so errors map to exit codes.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "io/config_loader.hpp"

namespace shz::cli {

// The config a command runs on: the file, or the embedded quick preset when
// no file is named; --set overrides applied either way.
inline SimConfig config_or_quick_preset(const std::string& path, const std::vector<std::string>& sets) {
  return path.empty() ? io::load_default_config(sets) : io::load_config_file(path, sets);
}

struct CommandRegistry {
  std::function<int()> action;
  int run() const { return action ? action() : 0; }
};

void add_run_commands(CLI::App& app, CommandRegistry& reg);   // run, resume
void add_info_command(CLI::App& app, CommandRegistry& reg);
void add_contact_command(CLI::App& app, CommandRegistry& reg);
void add_plot_command(CLI::App& app, CommandRegistry& reg);
void add_study_command(CLI::App& app, CommandRegistry& reg);   // study (docs/study.md)
void add_analyze_command(CLI::App& app, CommandRegistry& reg);
void add_bench_command(CLI::App& app, CommandRegistry& reg);     // bench (docs/performance.md)

}  // namespace shz::cli
