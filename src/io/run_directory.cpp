#include "io/run_directory.hpp"

#include <sys/time.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <system_error>

#include "io/atomic_file.hpp"
#include "io/json_io.hpp"

namespace fs = std::filesystem;

namespace shz::io {
namespace {

[[noreturn]] void fail(const std::string& msg, const std::error_code& ec) {
  throw std::runtime_error(msg + ": " + ec.message());
}

bool holds_run(const fs::path& d) {
  std::error_code ec;
  return fs::exists(d / "results.json", ec) || fs::exists(d / "config.toml", ec) ||
         fs::exists(d / "checkpoints", ec);
}

void remove_owned(const fs::path& d) {
  std::error_code ec;
  auto remove = [&](const fs::path& p) {
    // symlink_status: a user's symlink named like an output is removed as a
    // link, never followed into whatever it points at.
    if (!fs::exists(fs::symlink_status(p, ec))) return;
    fs::remove_all(p, ec);
    if (ec) fail("cannot remove '" + p.string() + "'", ec);
  };
  for (const auto& name : RunDirectory::owned_outputs()) {
    if (name == "fields.*") continue;
    std::string n = name;
    if (!n.empty() && n.back() == '/') n.pop_back();
    remove(d / n);
  }
  std::vector<fs::path> fields;
  for (fs::directory_iterator it(d, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string fname = it->path().filename().string();
    if (fname.rfind("fields.", 0) == 0) fields.push_back(it->path());
  }
  if (ec) fail("cannot list run directory '" + d.string() + "'", ec);
  for (const auto& p : fields) remove(p);
}

[[noreturn]] void busy(const std::string& dir, const LockHolder& h, bool force) {
  std::string msg = "run directory '" + dir + "' is in use by " + h.describe() + "; nothing was changed. Wait for it " +
                    "to end" + (h.pid > 0 ? ", or stop it first (kill " + std::to_string(h.pid) + ")" : "");
  if (force) msg += "; --force does not override a running process";
  throw LockBusy(msg, h);
}

// Temp files of atomic writes (name.tmp.<pid>) are only ever left by a
// process that died mid-write; the lock holder removes them (on a nearly
// full disk they hold the space a resume needs).
void remove_stale_temps(const fs::path& d) {
  std::error_code ec;
  for (const char* sub : {"", "checkpoints", "snapshots", "samples"}) {
    const fs::path p = *sub ? d / sub : d;
    for (fs::directory_iterator it(p, ec), end; !ec && it != end; it.increment(ec))
      if (is_atomic_temp_name(it->path().filename().string()) && it->is_regular_file(ec)) fs::remove(it->path(), ec);
    ec.clear();
  }
}

}  // namespace

void RunDirectory::take_lock(const std::string& command, bool force) {
  const std::string p = path(kLockFile);
  try {
    lock_ = std::make_shared<FileLock>(FileLock::acquire(p, command));
  } catch (const LockBusy& e) {
    busy(dir_, e.holder, force);
  }
  if (!lock_->held()) {
    const std::string w = "cannot lock '" + p + "' (" + lock_->unsupported() +
                          "): this filesystem has no flock, so nothing stops a second process from writing this run "
                          "directory at the same time";
    std::cerr << "shearzone: warning: " << w << "\n";
    try_log("warning: " + w);
    return;
  }
  remove_stale_temps(dir_);
}

const std::vector<std::string>& RunDirectory::owned_outputs() {
  static const std::vector<std::string> names = {
      "config.toml",   "log.txt",      "timeseries.csv", "results.json",       "snapshots/",
      "snapshots.pvd", "checkpoints/", "fields.*",       "profile.csv",        "figures/",
      "samples/",      "segregation.csv", "blocks.csv",  "block_profiles.csv", "evolution.csv"};
  return names;
}

RunDirectory RunDirectory::create(const std::string& dir, bool force, const std::string& command) {
  if (dir.empty()) throw std::runtime_error("run directory: empty path");
  const fs::path d(dir);
  std::error_code ec;
  const auto st = fs::status(d, ec);
  RunDirectory rd(dir);
  if (fs::exists(st)) {
    if (!fs::is_directory(st))
      throw std::runtime_error("run directory '" + dir + "' exists and is not a directory");
    // A live run is named before anything else, --force or not.
    const LockProbe probe = FileLock::probe(rd.path(kLockFile));
    if (probe.state == LockProbe::Held && !probe.mine) busy(dir, probe.holder, force);
    if (!force && holds_run(d))
      throw std::runtime_error("run directory '" + dir +
                               "' already exists (use --force to overwrite)");
    rd.take_lock(command, force);
    // Even without a finished run's markers, leftovers of a run that died
    // early (log, snapshots) must not mix with the new run's outputs.
    if (force) remove_owned(d);
  } else {
    fs::create_directories(d, ec);
    if (ec) fail("cannot create run directory '" + dir + "'", ec);
    rd.take_lock(command, force);
  }
  return rd;
}

RunDirectory RunDirectory::open(const std::string& dir) {
  std::error_code ec;
  const auto st = fs::status(dir, ec);
  if (!fs::exists(st)) throw std::runtime_error("run directory '" + dir + "' does not exist");
  if (!fs::is_directory(st))
    throw std::runtime_error("run directory '" + dir + "' is not a directory");
  return RunDirectory(dir);
}

RunDirectory RunDirectory::open_for_writing(const std::string& dir, const std::string& command) {
  RunDirectory rd = open(dir);
  rd.take_lock(command, false);
  return rd;
}

RunStatus RunDirectory::status(const std::string& dir) {
  RunStatus st;
  std::error_code ec;
  if (!fs::exists(dir, ec) && !ec) {
    st.state = "not started";
    return st;
  }
  const RunDirectory rd = open(dir);
  st.lock = FileLock::probe(rd.path(kLockFile));
  bool digest = false;
  if (rd.exists("results.json")) {
    try {
      const nlohmann::json j = read_json(rd.path("results.json"));
      if (j.is_object()) {
        if (j.contains("status") && j["status"].is_string()) st.recorded = j["status"].get<std::string>();
        if (j.contains("status_message") && j["status_message"].is_string())
          st.message = j["status_message"].get<std::string>();
        digest = j.contains("final_state_digest") && j["final_state_digest"].is_string() &&
                 !j["final_state_digest"].get<std::string>().empty();
      }
    } catch (const std::exception& e) {
      st.message = e.what();
    }
  }
  if (st.lock.state == LockProbe::Held) st.state = "running";
  else if (st.lock.state == LockProbe::Unknown) st.state = "unknown";
  else if (st.recorded == "finished" || st.recorded == "interrupted" || st.recorded == "failed") st.state = st.recorded;
  else if (st.recorded.empty() && digest) st.state = "finished";  // a run from before the status was recorded
  else if (!st.recorded.empty() || holds_run(fs::path(dir))) st.state = "died";
  else st.state = "not started";
  return st;
}

std::string RunDirectory::path(const std::string& name) const {
  return (fs::path(dir_) / name).string();
}

bool RunDirectory::exists(const std::string& name) const {
  std::error_code ec;
  return fs::exists(fs::path(dir_) / name, ec);
}

std::string RunDirectory::ensure_subdir(const std::string& name) const {
  const std::string p = path(name);
  std::error_code ec;
  fs::create_directories(p, ec);
  if (ec) fail("cannot create directory '" + p + "'", ec);
  return p;
}

void RunDirectory::log(const std::string& line) const {
  const std::string p = path("log.txt");
  std::FILE* f = std::fopen(p.c_str(), "a");
  if (!f) throw std::runtime_error("cannot open log '" + p + "': " + std::strerror(errno));
  timeval tv{};
  ::gettimeofday(&tv, nullptr);
  std::tm tm{};
  ::localtime_r(&tv.tv_sec, &tm);
  char stamp[40];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%S", &tm);
  const int ok = std::fprintf(f, "%s.%03d %s\n", stamp, static_cast<int>(tv.tv_usec / 1000), line.c_str());
  const int fl = std::fflush(f);
  const int err = errno;
  std::fclose(f);
  if (ok < 0 || fl != 0) throw std::runtime_error("cannot write log '" + p + "': " + std::strerror(err));
}

bool RunDirectory::try_log(const std::string& line) const noexcept {
  try {
    log(line);
    return true;
  } catch (...) {
    return false;
  }
}

void RunDirectory::record_status(const std::string& status, const std::string& message) const {
  merge_into_results(path("results.json"), {{"status", status}, {"status_message", message}});
}

}  // namespace shz::io
