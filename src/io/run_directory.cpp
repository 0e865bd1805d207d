#include "io/run_directory.hpp"

#include <sys/time.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <stdexcept>
#include <system_error>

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

}  // namespace

const std::vector<std::string>& RunDirectory::owned_outputs() {
  static const std::vector<std::string> names = {
      "config.toml",   "log.txt",      "timeseries.csv", "results.json", "snapshots/",
      "snapshots.pvd", "checkpoints/", "fields.*",       "profile.csv",  "figures/"};
  return names;
}

RunDirectory RunDirectory::create(const std::string& dir, bool force) {
  if (dir.empty()) throw std::runtime_error("run directory: empty path");
  const fs::path d(dir);
  std::error_code ec;
  const auto st = fs::status(d, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st))
      throw std::runtime_error("run directory '" + dir + "' exists and is not a directory");
    if (!force && holds_run(d))
      throw std::runtime_error("run directory '" + dir +
                               "' already exists (use --force to overwrite)");
    // Even without a finished run's markers, leftovers of a run that died
    // early (log, snapshots) must not mix with the new run's outputs.
    if (force) remove_owned(d);
  } else {
    fs::create_directories(d, ec);
    if (ec) fail("cannot create run directory '" + dir + "'", ec);
  }
  return RunDirectory(dir);
}

RunDirectory RunDirectory::open(const std::string& dir) {
  std::error_code ec;
  const auto st = fs::status(dir, ec);
  if (!fs::exists(st)) throw std::runtime_error("run directory '" + dir + "' does not exist");
  if (!fs::is_directory(st))
    throw std::runtime_error("run directory '" + dir + "' is not a directory");
  return RunDirectory(dir);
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

}  // namespace shz::io
