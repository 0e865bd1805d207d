#pragma once
// Verlet pair list with per-pair contact history and per-step results.
// Pair p joins particle a[p] (the smaller id, whose frame the history lives
// in) and particle b[p], whose position must be rotated by image[p] wedge
// angles to meet a. Forces are computed per pair and then gathered per
// particle through a CSR table, so no two threads ever write the same memory
// and the summation order is fixed: results do not depend on the thread count.
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"

namespace shz {

struct PairList {
  std::vector<std::int32_t> a, b;
  std::vector<std::int8_t> image;
  std::vector<Vec3> history;           // elastic tangential force on a, a's frame
  // results of the current step (force and torques in a's frame)
  std::vector<Vec3> force, torque_a, torque_b;
  std::vector<double> overlap;         // xi; <= 0 when apart
  // gather table: pairs touching particle i are entry[offset[i] .. offset[i+1]),
  // each coded as 2 * pair + (0 if i is a, 1 if i is b)
  std::vector<std::int32_t> offset, entry;

  std::size_t size() const { return a.size(); }
  void resize_results() {
    force.assign(a.size(), {});
    torque_a.assign(a.size(), {});
    torque_b.assign(a.size(), {});
    overlap.assign(a.size(), -1.0);
  }
  void build_gather(std::size_t n_particles);
};

}  // namespace shz
