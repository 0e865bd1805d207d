#pragma once
// Parameters of the split-bottom shear cell (SPEC §3). SI units; angles of the
// wedge in degrees as in the config, everything else in radians.
#include <optional>

namespace shz {

enum class FloorType { Rough, Smooth };

struct CellParams {
  double outer_radius = 0.075;   // R_o [m]
  double split_radius = 0.0476;  // R_s [m]
  double wedge_angle_deg = 360;  // alpha; 360 = full cell
  double inner_radius = -1;      // r_in [m]; < 0 = automatic (0 for the full cell)
  double omega = 0.52;           // disk angular velocity omega_o [rad/s]
  FloorType floor = FloorType::Rough;
  double gravity = 9.81;         // [m/s^2] along -z
};

// Wall material; unset fields take the touching particle's own value.
struct WallMaterialParams {
  std::optional<double> youngs_modulus;
  std::optional<double> poisson_ratio;
  std::optional<double> friction;
};

}  // namespace shz
