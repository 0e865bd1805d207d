#pragma once
// Verlet pair list with per-pair contact history and per-step results.
// Pair p joins particle a[p] (the smaller id, whose frame the history lives
// in) and particle b[p], whose position must be rotated by image[p] wedge
// angles to meet a. Forces are computed per pair and then gathered per
// particle through a CSR table, so no two threads ever write the same memory
// and the summation order is fixed: results do not depend on the thread count.
//
// Invariant kept by the engine: overlap[p] < 0 (apart at the last force
// evaluation) implies force, nxf and history of p are zero, so pairs that stay
// apart are not rewritten every step. A fresh list has overlap = 0 (unknown).
#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"

namespace shz {

struct PairList {
  std::vector<std::int32_t> a, b;
  std::vector<std::int8_t> image;
  std::vector<Vec3> history;           // elastic tangential force on a, a's frame
  // results of the last step of a run (Engine::run), in a's frame: force on
  // a, and n x f_t, from which the torques follow as -R_a (n x f_t) on a and
  // -R_b (n x f_t) on b; within a run only those the gather reads are kept
  std::vector<Vec3> force, nxf;
  std::vector<double> overlap;         // xi; <= 0 when apart
  // gather table: pairs touching particle i are entry[offset[i] .. offset[i+1]),
  // each coded as 4 * pair + side, side = 0 if i is a, 1 if i is b, 3 if i is b
  // and b meets a through a wedge image (its force must be rotated back)
  std::vector<std::int32_t> offset, entry;
  // first and last pair of particle i (entries are in pair order); INT32_MAX
  // and -1 for a particle without pairs. The thread whose pair range holds
  // a particle's first pair adds that range's pairs of it into its
  // accumulators directly, in the gather's order; the gather adds the rest
  // (Engine::forces_body).
  std::vector<std::int32_t> first, last;

  std::size_t size() const { return a.size(); }
  // The particle whose neighbour search listed pair q: the smaller index,
  // or a for a pair through a wedge image (Engine::rebuild, step 5). It is
  // nondecreasing in q in every list the engine builds.
  std::int32_t generator(std::size_t q) const { return generator_of(a[q], b[q], image[q]); }
  // The same rule for the particles a, b (any indexing) and image k.
  static std::int32_t generator_of(std::int32_t a, std::int32_t b, std::int8_t k) { return k != 0 ? a : std::min(a, b); }
  void resize_results() {
    force.assign(a.size(), {});
    nxf.assign(a.size(), {});
    overlap.assign(a.size(), 0.0);
  }
  // `fill` is scratch (kept by the caller to avoid reallocating every rebuild).
  void build_gather(std::size_t n_particles, std::vector<std::int32_t>& fill);
  void build_gather(std::size_t n_particles) {
    std::vector<std::int32_t> fill;
    build_gather(n_particles, fill);
  }
};

}  // namespace shz
