#pragma once
#include <optional>

namespace shz {

// Dissipation settings (SPEC §1). A_n applies to every pair unless a target
// restitution is given, in which case A_n is found per pair by inverting the
// Mueller–Poeschel Pade expression at `restitution_speed`.
struct ContactParams {
  double A_n = 4.1e-6;                      // [s]
  std::optional<double> restitution;        // target e in (0, 1]
  std::optional<double> restitution_speed;  // [m/s]; default omega_o R_s
};

}  // namespace shz
