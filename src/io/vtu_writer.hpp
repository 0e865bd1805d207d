#pragma once
// Particle snapshots for ParaView: one VTK XML UnstructuredGrid (.vtu) per
// snapshot, and a .pvd collection tying them to simulation time.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "analysis/sample_view.hpp"

namespace shz::io {

// Writes the particles as VTK_VERTEX cells with point data radius (Float64),
// species (Int32), velocity and angular_velocity (Float64 x3), fixed (UInt8)
// and id (Int64); raw appended binary with UInt64 block headers. `ids` may be
// empty (ids are then 0..N-1) or hold one id per particle. `time` and
// `lambda`, when finite, are stored as field data (TimeValue, lambda).
// Written atomically. Throws std::runtime_error (naming the path) if array
// sizes disagree or the file cannot be written.
void write_particles_vtu(const std::string& path, const ParticleSample& particles,
                         const std::vector<std::int64_t>& ids = {},
                         double time = std::numeric_limits<double>::quiet_NaN(),
                         double lambda = std::numeric_limits<double>::quiet_NaN());

// The VTU document write_particles_vtu writes, as bytes.
std::string particles_vtu_bytes(const ParticleSample& particles,
                                const std::vector<std::int64_t>& ids = {},
                                double time = std::numeric_limits<double>::quiet_NaN(),
                                double lambda = std::numeric_limits<double>::quiet_NaN());

// A parallel snapshot's index (.pvtu): the arrays write_particles_vtu
// writes, and the pieces (.vtu files, relative to the .pvtu's directory) that
// hold them; ParaView reads the pieces as one data set, in the listed order.
// Written atomically.
std::string particles_pvtu_bytes(const std::vector<std::string>& pieces);
void write_particles_pvtu(const std::string& path, const std::vector<std::string>& pieces);

// snapshots.pvd. Rewritten atomically after every change, so a crash leaves
// a collection that lists only snapshots already on disk.
class PvdCollection {
 public:
  struct Entry {
    double timestep = 0;
    std::string file;  // relative to the .pvd's directory
  };

  // Opens `pvd_path`, reading back the entries of an existing collection
  // (so a resumed run continues its numbering); a missing file starts empty.
  // Throws std::runtime_error naming the path if an existing file is not a
  // collection this class can read.
  explicit PvdCollection(std::string pvd_path);

  // Appends (or, if `file` is already listed, replaces) an entry and rewrites
  // the collection.
  void add(double timestep, const std::string& file);

  // Drops entries with timestep > t (a resume from a checkpoint at t), then
  // rewrites the collection. Returns the dropped entries, so the caller can
  // delete their files if it wants.
  std::vector<Entry> truncate_after(double t);

  const std::vector<Entry>& entries() const { return entries_; }
  const std::string& path() const { return path_; }

  // One more than the largest number in a listed "..._<digits>.vtu" (or
  // .pvtu) name (0 if none): the index of the next snapshot.
  std::size_t next_index() const;

  // "snapshots/snap_000012.vtu" for index 12.
  static std::string snapshot_name(std::size_t index);
  // A snapshot in pieces: "snapshots/snap_000012.pvtu", and its piece k,
  // "snapshots/snap_000012_p3.vtu".
  static std::string parallel_snapshot_name(std::size_t index);
  static std::string piece_name(std::size_t index, int piece);

 private:
  void save() const;
  std::string path_;
  std::vector<Entry> entries_;
};

}  // namespace shz::io
