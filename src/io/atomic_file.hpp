#pragma once
// Crash-safe file replacement: a reader (or a resumed run) sees either the old
// content or the new one, never a half-written file.
#include <string>
#include <string_view>

namespace shz::io {

// Writes `bytes` to `path` + ".tmp.<pid>", fsyncs it, renames it over `path`
// and fsyncs the containing directory so the rename itself survives a crash.
// Throws std::runtime_error naming the path and the OS reason on failure
// ("cannot write '...tmp.123': No space left on device"); the temp file is
// removed on any failure and `path` keeps its old content. The temp name is
// per process, so two threads must not write the same path at the same time.
void write_file_atomic(const std::string& path, std::string_view bytes);

// The temp-file name write_file_atomic (and other atomic writers) use.
std::string atomic_temp_path(const std::string& path);

// Whether `name` (a file name, not a path) is such a temp file: it ends in
// ".tmp." followed by digits. A process holding the run directory's lock
// removes the ones a killed process left behind.
bool is_atomic_temp_name(const std::string& name);

// Makes a fully written `tmp` the new `path`: fsync tmp, rename, fsync the
// directory. For writers that produce the temp file themselves.
// Removes `tmp` and throws on failure.
void commit_atomic(const std::string& tmp, const std::string& path);

// Fault injection for tests (docs/running.md, "Testing faults"): the
// environment variable SHZ_FAULT_INJECT holds comma-separated rules
// ERR:SUBSTRING[:SKIP]. A write whose path contains SUBSTRING, after the
// first SKIP such writes of this process, fails as if the OS had returned ERR
// (ENOSPC, EIO or EDQUOT) half way through it; every later matching write
// fails too, as on a full disk. ERR = STOP instead makes the process stop
// itself (SIGSTOP) once, half way through that write, so a test can kill it
// in the middle of a write. Covers write_file_atomic (checkpoints, HDF5 and
// VTU files, JSON, config) and CsvWriter rows.
struct InjectedFault {
  int error = 0;      // errno to fail with; 0: none
  bool stop = false;  // raise SIGSTOP half way through the write
};
// The fault for one write to `path` (counts the write). Throws
// std::runtime_error if SHZ_FAULT_INJECT does not parse.
InjectedFault injected_fault(const std::string& path);
// Re-reads SHZ_FAULT_INJECT and resets the counts (tests that setenv()).
void reload_fault_injection();

}  // namespace shz::io
