#pragma once
// The directory one run writes into. Creating it guards a finished or
// running simulation from being overwritten by accident; --force clears only
// files shearzone itself writes, so notes or scripts a user keeps in the run
// directory survive a rerun. One process at a time writes a run directory:
// it holds an advisory lock on DIR/.shearzone.lock (io/file_lock.hpp).
#include <memory>
#include <string>
#include <vector>

#include "io/file_lock.hpp"

namespace shz::io {

// What a run directory's results.json and lock say about its run
// (docs/running.md, "Status").
struct RunStatus {
  std::string recorded;  // results.json "status" ("" if none)
  std::string message;   // results.json "status_message"
  LockProbe lock;        // whether a process holds the directory now
  // "running" (a process holds the lock), "finished", "interrupted",
  // "failed", "died" (no process holds it, yet no end was recorded: killed,
  // crashed, or the end could not be written), "not started", or "unknown"
  // (the filesystem cannot tell whether a process holds it).
  std::string state;
};

class RunDirectory {
 public:
  static constexpr const char* kLockFile = ".shearzone.lock";

  // Prepares `dir` for a fresh run, creating it (and its parents) if needed,
  // and takes its lock. Throws LockBusy if another process holds the lock
  // (--force or not), std::runtime_error if `dir` already holds a run
  // (results.json, config.toml or checkpoints/) and `force` is false, or if
  // it exists and is not a directory; in all three cases before changing
  // anything. With `force`, removes shearzone's own outputs first.
  // `command` ("shearzone run") is recorded in the lock file for others.
  static RunDirectory create(const std::string& dir, bool force, const std::string& command = "shearzone run");

  // An existing run directory, for reading (info, plot). Throws if it is
  // missing or not a directory. Takes no lock.
  static RunDirectory open(const std::string& dir);

  // An existing run directory to write into (resume, analyze): as open(),
  // then takes the lock (LockBusy if another process holds it) and removes
  // temporary files a killed process left behind.
  static RunDirectory open_for_writing(const std::string& dir, const std::string& command);

  // The names (relative to the run directory) shearzone owns. Entries ending
  // in '/' are directories; "fields.*" matches any file starting "fields.".
  static const std::vector<std::string>& owned_outputs();

  // The status of the run in `dir`, from results.json and the lock; a
  // directory that does not exist has "not started".
  static RunStatus status(const std::string& dir);

  const std::string& dir() const { return dir_; }
  std::string path(const std::string& name) const;
  bool exists(const std::string& name) const;

  // Creates the subdirectory `name` (e.g. "snapshots") if missing; returns its path.
  std::string ensure_subdir(const std::string& name) const;

  // Appends "<local ISO time> <line>" to log.txt and flushes it. Each call
  // opens in append mode, so copies of a RunDirectory and a resumed run all
  // append to the same log without losing earlier lines.
  void log(const std::string& line) const;
  // As log(), but reports failure by its return value instead of throwing:
  // for recording an error, which must not be hidden by a second one.
  bool try_log(const std::string& line) const noexcept;

  // Sets "status" and "status_message" in results.json (creating it if
  // missing): "running", "finished", "interrupted" or "failed".
  void record_status(const std::string& status, const std::string& message) const;

 private:
  explicit RunDirectory(std::string dir) : dir_(std::move(dir)) {}
  void take_lock(const std::string& command, bool force);
  std::string dir_;
  std::shared_ptr<FileLock> lock_;  // shared by copies; released with the last
};

}  // namespace shz::io
