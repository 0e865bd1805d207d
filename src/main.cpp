// shearzone command-line entry point; the commands live in src/cli/.
#include "cli/app.hpp"
#include "io/runtime_env.hpp"

int main(int argc, char** argv) {
  shz::io::reexec_with_runtime_defaults(argv);  // OpenMP waiting, huge pages (io/runtime_env.hpp)
  return shz::cli::main(argc, argv);
}
