#pragma once
// The directory one run writes into. Creating it guards a finished or
// running simulation from being overwritten by accident; --force clears only
// files shearzone itself writes, so notes or scripts a user keeps in the run
// directory survive a rerun.
#include <string>
#include <vector>

namespace shz::io {

class RunDirectory {
 public:
  // Prepares `dir` for a fresh run, creating it (and its parents) if needed.
  // Throws std::runtime_error if `dir` already holds a run (results.json,
  // config.toml or checkpoints/) and `force` is false, or if it exists and is
  // not a directory. With `force`, removes shearzone's own outputs first.
  static RunDirectory create(const std::string& dir, bool force);

  // An existing run directory, for resume/analyze. Throws if it is missing or
  // not a directory.
  static RunDirectory open(const std::string& dir);

  // The names (relative to the run directory) shearzone owns. Entries ending
  // in '/' are directories; "fields.*" matches any file starting "fields.".
  static const std::vector<std::string>& owned_outputs();

  const std::string& dir() const { return dir_; }
  std::string path(const std::string& name) const;
  bool exists(const std::string& name) const;

  // Creates the subdirectory `name` (e.g. "snapshots") if missing; returns its path.
  std::string ensure_subdir(const std::string& name) const;

  // Appends "<local ISO time> <line>" to log.txt and flushes it. Each call
  // opens in append mode, so copies of a RunDirectory and a resumed run all
  // append to the same log without losing earlier lines.
  void log(const std::string& line) const;

 private:
  explicit RunDirectory(std::string dir) : dir_(std::move(dir)) {}
  std::string dir_;
};

}  // namespace shz::io
