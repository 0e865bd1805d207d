#pragma once
// Runs the shearzone binary from tests: exit code, captured output, and a
// child process handle for interruption tests.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace shz::test {

struct CmdResult {
  int code = -1;
  std::string out;  // stdout + stderr
};

inline std::string tiny_config() { return std::string(SHZ_SOURCE_DIR) + "/tests/cli/tiny.toml"; }

inline std::string fresh_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("shz_cli_" + name + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(d);
  return d.string();
}

inline CmdResult run_cli(const std::string& args) {
  const std::string log = fresh_dir("log") + ".txt";
  const std::string cmd = std::string(SHZ_BINARY) + " " + args + " > " + log + " 2>&1";
  const int rc = std::system(cmd.c_str());
  CmdResult r;
  r.code = WIFEXITED(rc) ? WEXITSTATUS(rc) : 128 + WTERMSIG(rc);
  std::ifstream f(log);
  std::stringstream ss;
  ss << f.rdbuf();
  r.out = ss.str();
  std::filesystem::remove(log);
  return r;
}

// Starts the binary with args (no shell), output to `log`.
inline pid_t spawn_cli(const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    FILE* f = std::fopen(log.c_str(), "w");
    if (f) { dup2(fileno(f), 1); dup2(fileno(f), 2); }
    std::vector<char*> argv;
    std::string bin = SHZ_BINARY;
    argv.push_back(bin.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(bin.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

inline int wait_exit(pid_t pid) {
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

inline std::string read_file(const std::string& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Value of "final_state_digest" in results.json (plain text search keeps the
// test independent of the JSON library).
inline std::string digest_of(const std::string& dir) {
  const std::string j = read_file(dir + "/results.json");
  const auto k = j.find("\"final_state_digest\"");
  if (k == std::string::npos) return "";
  const auto a = j.find('"', j.find(':', k) + 1);
  const auto b = j.find('"', a + 1);
  return j.substr(a + 1, b - a - 1);
}

// Waits until `path` exists or the child exits; true if it exists.
inline bool wait_for_file(const std::string& path, pid_t pid, double max_seconds) {
  const auto t0 = std::chrono::steady_clock::now();
  while (!std::filesystem::exists(path)) {
    int st;
    if (waitpid(pid, &st, WNOHANG) == pid) return false;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > max_seconds) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

}  // namespace shz::test
