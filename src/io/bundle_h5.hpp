#pragma once
// DataBundle <-> HDF5 file (checkpoints, field files). Each entry is a 1-D
// dataset; a '/' in its name makes groups, so h5py/h5dump users see a tree.
// The bundle's string attributes live on the root group, next to a "checksum"
// attribute that lets a reader tell a damaged file from a good one, which is
// what decides whether a resume can trust a checkpoint.
#include <stdexcept>
#include <string>

#include "core/data_bundle.hpp"

namespace shz::io {

// A file that is not a readable, intact bundle: HDF5 could not read it, it
// holds something a bundle cannot, or its checksum does not match.
class BundleCorrupt : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The checksum stored in the "checksum" attribute, as 16 hex digits: FNV-1a
// over the entries of all three kinds in sorted name order (for each: name
// bytes, a NUL, a kind byte 'd'/'i'/'u', the element count as uint64, the
// data bytes), then over the attributes in sorted key order (key bytes, a
// NUL, value length as uint64, value bytes).
std::string bundle_checksum(const DataBundle& b);

// Writes `b` atomically: HDF5 builds the file in memory, write_file_atomic
// puts it on disk (temp file, fsync, rename), so a failure there names the
// file and the OS reason and leaves an existing `path` as it was. Entry names must be non-empty '/'-separated paths
// without empty, "." or ".." components, unique across the three kinds, and
// no name may be a group of another (both "a" and "a/b"); "checksum" is a
// reserved attribute key. Throws std::runtime_error naming the path and the
// reason on invalid input or any write failure.
void write_bundle_h5(const std::string& path, const DataBundle& b);

// Reads a bundle written by write_bundle_h5. Throws std::runtime_error if
// `path` does not exist; BundleCorrupt (naming the path) on any HDF5 failure,
// on datasets of a type or shape a bundle cannot hold, and, if `verify`, on a
// missing or mismatching checksum. The returned attrs exclude "checksum".
DataBundle read_bundle_h5(const std::string& path, bool verify = true);

}  // namespace shz::io
