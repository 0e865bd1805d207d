#include "io/python_script.hpp"

#include <sys/wait.h>

#include <cstdlib>

#ifndef SHZ_SOURCE_DIR
#define SHZ_SOURCE_DIR "."
#endif

namespace shz::io {

namespace {
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}
}  // namespace

std::string script_path(const std::string& name) {
  if (const char* env = std::getenv("SHEARZONE_SCRIPTS")) return std::string(env) + "/" + name;
  return std::string(SHZ_SOURCE_DIR) + "/scripts/" + name;
}

int run_python_script(const std::string& script, const std::string& arg) {
  const std::string cmd = "/usr/bin/python3 " + shell_quote(script) + " " + shell_quote(arg);
  const int rc = std::system(cmd.c_str());
  if (rc == -1) return 127;
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 128 + WTERMSIG(rc);
}

}  // namespace shz::io
