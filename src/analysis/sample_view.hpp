#pragma once
// What the analysis sees of one instant of a simulation: particles and
// contacts, in plain arrays. The engine fills it; the analysis never sees the
// engine. Positions are in the lab frame, cell axis along z through (0, 0).
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"

namespace shz {

struct ParticleSample {
  std::vector<Vec3> x, v, w;           // position, velocity, angular velocity
  std::vector<double> radius, mass;
  std::vector<std::int32_t> species;   // 0 = A, 1 = B
  std::vector<std::uint8_t> fixed;     // 0 mobile, 1 glued and rotating with the disk, 2 glued static
  std::size_t size() const { return x.size(); }
};

// One record per contact. `force` acts on the body at `a` (a particle centre);
// `b` is the other end of the branch vector: the centre of the partner (its
// periodic image where the contact crosses a wedge boundary) or, for a wall
// contact, the contact point. Contact stress contribution: force ⊗ (a - b).
struct ContactSample {
  std::vector<Vec3> force, a, b;
  std::vector<std::int32_t> i, j;      // particle indices into ParticleSample; j = -1 for walls
  std::size_t size() const { return force.size(); }
};

struct Snapshot {
  double time = 0, lambda = 0;
  ParticleSample particles;
  ContactSample contacts;
};

}  // namespace shz
