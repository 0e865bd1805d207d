// shearzone command-line entry point; the commands live in src/cli/.
#include <unistd.h>

#include <cstdlib>

#include "cli/app.hpp"

int main(int argc, char** argv) {
  // libgomp's default busy-waiting at barriers collapses when another process
  // shares the cores (seen: 96 % of the time spinning, 20x slower steps on a
  // loaded 2-core machine). Passive waiting costs little per step and stays
  // fast under load. libgomp reads the variable when it loads, before main,
  // so set it and re-execute once; an explicit user setting is respected.
  if (std::getenv("OMP_WAIT_POLICY") == nullptr && std::getenv("SHEARZONE_NO_REEXEC") == nullptr) {
    setenv("OMP_WAIT_POLICY", "passive", 1);
    setenv("SHEARZONE_NO_REEXEC", "1", 1);
    execv("/proc/self/exe", argv);  // on failure just continue with the default policy
  }
  return shz::cli::main(argc, argv);
}
