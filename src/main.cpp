// shearzone command-line entry point; the commands live in src/cli/.
#include "cli/app.hpp"

int main(int argc, char** argv) { return shz::cli::main(argc, argv); }
