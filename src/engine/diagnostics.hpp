#pragma once
// What a driver reads off an engine's state between steps: summary numbers
// (stats), a health check that names the first particle in trouble, and the
// heap the state holds. Read-only functions of the state.
#include <cstdint>
#include <string>

#include "engine/engine_state.hpp"
#include "geometry/walls.hpp"

namespace shz {

struct EngineStats {
  double kinetic_energy = 0;      // translational + rotational, free particles
  long contacts = 0;              // particle-particle + particle-wall contacts with xi > 0
  double max_overlap_over_d = 0;  // max xi / (2 R_min of the pair)
  double disk_torque = 0;         // z-torque exerted by the material on everything rotating with the disk
  long free_particles = 0;
};
EngineStats state_stats(const EngineState& s, const WallSet& walls);

struct HealthReport {
  bool ok = true;
  std::string message;
  std::int64_t particle_id = -1;
};
// Fails on the first particle that is not finite, that left the cylinder of
// escape_radius or the heights (-escape_z / 10, escape_z) while free, or
// whose pair overlaps more than max_overlap_over_d of the smaller diameter.
HealthReport state_health(const EngineState& s, double max_overlap_over_d, double escape_radius, double escape_z);

// Heap bytes held by the state's arrays (capacity, not size).
std::size_t state_bytes(const EngineState& s);

}  // namespace shz
