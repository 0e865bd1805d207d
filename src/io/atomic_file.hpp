#pragma once
// Crash-safe file replacement: a reader (or a resumed run) sees either the old
// content or the new one, never a half-written file.
#include <string>

namespace shz::io {

// Writes `bytes` to `path` + ".tmp.<pid>", fsyncs it, renames it over `path`
// and fsyncs the containing directory so the rename itself survives a crash.
// Throws std::runtime_error naming the path and the OS reason on failure; the
// temp file is removed on any failure. The temp name is per process, so two
// threads must not write the same path at the same time.
void write_file_atomic(const std::string& path, const std::string& bytes);

// The temp-file name write_file_atomic (and other atomic writers) use.
std::string atomic_temp_path(const std::string& path);

// Makes a fully written `tmp` the new `path`: fsync tmp, rename, fsync the
// directory. For writers (HDF5) that produce the temp file themselves.
// Removes `tmp` and throws on failure.
void commit_atomic(const std::string& tmp, const std::string& path);

}  // namespace shz::io
