#include "cli/app.hpp"

#include <CLI/CLI.hpp>
#include <iostream>

namespace shz::cli {

int main(int argc, char** argv) {
  CLI::App app{"shearzone: DEM of sheared granular mixtures in a split-bottom cell"};
  app.require_subcommand(1);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return 0;
}

}  // namespace shz::cli
