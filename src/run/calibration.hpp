#pragma once
// A short timing run on this machine, for wall-time estimates (`info`).
#include "run/model.hpp"

namespace shz::run {

struct Calibration {
  double particle_steps_per_second = 0;
  double bytes_per_particle = 0;
  long particles = 0;
  double steps_per_rebuild = 0;
};

// Times `steps` steps of a dense packing of the model's particles (a slightly
// compressed cubic lattice inside the cell, so every particle has ~6 contacts,
// like the settled bed) with at most `max_particles` particles.
Calibration calibrate(const Model& m, long max_particles = 4000, long steps = 300);

}  // namespace shz::run
