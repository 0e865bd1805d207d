#pragma once

namespace shz {

struct RunParams {
  double lambda_end = 104.0;    // shear displacement omega_o t at which shearing stops [rad]
  double dt = 0.0;              // time step [s]; 0 = automatic
  double dt_fraction = 0.15;    // automatic dt = dt_fraction * Rayleigh time of the stiffest species
  double skin = 0.1;            // Verlet skin as a fraction of the largest diameter
  int threads = 0;              // 0 = OpenMP default
  double max_overlap = 0.35;    // health limit: overlap / diameter (see docs/running.md for the choice)
};

}  // namespace shz
