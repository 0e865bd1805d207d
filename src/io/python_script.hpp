#pragma once
// The figure scripts in scripts/ run with Debian's /usr/bin/python3 (where
// python3-matplotlib is installed), not whatever python3 is first on PATH.
#include <string>

namespace shz::io {

// scripts/<name> of the source tree, or $SHEARZONE_SCRIPTS/<name> when set.
std::string script_path(const std::string& name);
// Runs /usr/bin/python3 script arg; returns its exit code (127 if it could not start).
int run_python_script(const std::string& script, const std::string& arg);

}  // namespace shz::io
