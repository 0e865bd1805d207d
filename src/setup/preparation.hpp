#pragma once
// Preparation steps after insertion (SPEC §4): settling criterion, filling
// height, gluing of the floor layer.
#include "engine/engine.hpp"
#include "setup/sample_params.hpp"
#include "setup/shear_cell.hpp"

namespace shz {

// Background damping used while settling: a drag -m v / tau with tau chosen so
// that the terminal fall speed is `terminal_speed`. It keeps impact speeds (and
// so the transient overlaps of the soft species) small and is switched off
// before shearing; the settled packing is then relaxed without it.
double settling_damping_rate(double gravity, double terminal_speed);

// The preparation's settling schedule, shared by the run driver and
// `shearzone bench` so that both settle the same bed: the damped terminal fall
// speed [m/s] and the simulated time between settling checks [s].
inline constexpr double kSettleTerminalSpeed = 0.1;
inline constexpr double kSettleCheckInterval = 0.01;

// Mean kinetic energy per free particle divided by m_mean g d_mean: the
// dimensionless settling measure compared with prepare.settle_energy.
double settling_measure(const Engine& e, double gravity);

// Filling height: the floor is divided into square columns of two mean
// diameters; in each column fully inside the cell the highest particle top
// (z + R) is taken; H is the mean over those columns.
double measure_filling_height(const Particles& p, const ShearCell& cell, double d_mean);

struct GlueResult { long rotating = 0, still = 0; };
// Glue every free particle whose bottom is within gap_fraction * d of the floor:
// inside R_s it will turn with the disk, outside it stays still; particles
// straddling the split radius are left free.
GlueResult glue_floor_layer(Engine& e, const ShearCell& cell, double gap_fraction);

}  // namespace shz
