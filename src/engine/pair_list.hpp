#pragma once
// Verlet pair list with per-pair contact history and per-step results.
// Pair p joins particle a[p] (the smaller id, whose frame the history lives
// in) and particle b[p], whose position must be rotated by image[p] wedge
// angles to meet a. Forces are computed per pair and added into the
// particles' accumulators in pair order, by the thread that owns each
// particle (Engine::pair_loop), so no two threads ever write the same
// memory and every sum is added in the same order: results do not depend on
// the thread count.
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
  // -R_b (n x f_t) on b
  std::vector<Vec3> force, nxf;
  std::vector<double> overlap;         // xi; <= 0 when apart

  std::size_t size() const { return a.size(); }
  // The particle whose neighbour search listed pair q: the smaller index,
  // or a for a pair through a wedge image (engine/pair_search.hpp). It is
  // nondecreasing in q in every list the engine builds.
  std::int32_t generator(std::size_t q) const { return generator_of(a[q], b[q], image[q]); }
  // The same rule for the particles a, b (any indexing) and image k.
  static std::int32_t generator_of(std::int32_t a, std::int32_t b, std::int8_t k) { return k != 0 ? a : std::min(a, b); }
  // For a new list: overlap 0 (unknown) for every pair. force and nxf are
  // only resized, not cleared: the first evaluation writes them for every
  // pair that anyone reads (the last step of every run stores them all).
  // Grown to exactly the list's size: a plain resize doubles the capacity
  // whenever it grows, which the memory per particle would show.
  void resize_results() {
    for (std::vector<Vec3>* r : {&force, &nxf}) {
      if (r->capacity() < a.size()) r->reserve(a.size());
      r->resize(a.size());
    }
    overlap.assign(a.size(), 0.0);
  }
};

}  // namespace shz
