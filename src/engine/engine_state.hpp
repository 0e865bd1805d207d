#pragma once
// An engine's evolving state, and the three things done with it as a whole:
// save it (bit-exact: a restored state continues the identical trajectory),
// restore it, and hash it into the digest that tells two runs' ends apart.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/data_bundle.hpp"
#include "engine/pair_list.hpp"
#include "engine/particles.hpp"
#include "geometry/walls.hpp"

namespace shz {

struct EngineState {
  Particles p;
  PairList pairs;
  std::vector<Vec3> x_ref;  // positions at the last rebuild (the rebuild trigger)
  // Per particle, of the last step (analysis): the z-torque it exerts on
  // everything rotating with the disk, and each wall's force on it.
  std::vector<double> disk_torque;
  std::array<std::vector<Vec3>, kMaxWalls> wall_force;
  double glued_omega = 0;  // angular velocity of the glued rotating particles
  double time = 0;
  long steps = 0, rebuilds = 0;
  bool need_rebuild = true;  // the list is to be rebuilt before the next forces
  bool have_forces = false;  // f and t hold the forces of the current positions
};

// The state with the walls' angular velocities and the engine's damping and
// dt, as named arrays under "engine/".
DataBundle save_state(const EngineState& s, const WallSet& walls, double damping, double dt);
// The inverse of save_state, into s, the walls' angular velocities, damping
// and dt; s is left as it was if the bundle's arrays are inconsistent
// (std::runtime_error) or missing (std::out_of_range).
void restore_state(const DataBundle& b, EngineState& s, WallSet& walls, double& damping, double& dt);
// FNV-1a of the step count, every particle's id, x, v, w and wall springs in
// id order, and every nonzero pair spring keyed by the pair's ids: the same
// for the same physical state whatever the particles' order in memory.
std::string state_digest(const EngineState& s, int n_walls);

}  // namespace shz
