#pragma once
// The paper's two species (SPEC §1, paper Table 2), shared by the contact tests.
#include "contact/material.hpp"

namespace shz::test {

inline Species species_A() {
  return Species{.name = "A", .diameter = 2.5e-3, .polydispersity = 0.08, .density = 1017,
                 .material = {.youngs_modulus = 50e3, .poisson_ratio = 0.40, .friction = 0.005}};
}

inline Species species_B() {
  return Species{.name = "B", .diameter = 3.0e-3, .polydispersity = 0.08, .density = 1017,
                 .material = {.youngs_modulus = 5000e3, .poisson_ratio = 0.40, .friction = 0.20}};
}

inline constexpr double kPaperA_n = 4.1e-6;      // [s], paper §2.2
inline constexpr double kOmegaRs = 0.52 * 0.0476;  // omega_o R_s = 0.024752 m/s (SPEC §3)

}  // namespace shz::test
