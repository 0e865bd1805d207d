#pragma once
// Material of one species (paper Table 2) or of a wall. SI units.
#include <string>

namespace shz {

struct Material {
  double youngs_modulus = 0;  // E [Pa]
  double poisson_ratio = 0;   // nu [-]
  double friction = 0;        // mu [-]
  double shear_modulus() const { return youngs_modulus / (2.0 * (1.0 + poisson_ratio)); }
};

struct Species {
  std::string name;
  double diameter = 0;        // mean diameter d [m]
  double polydispersity = 0;  // diameters uniform in [(1-p) d, (1+p) d]
  double density = 0;         // [kg/m^3]
  Material material;
  double min_radius() const { return 0.5 * diameter * (1.0 - polydispersity); }
  double max_radius() const { return 0.5 * diameter * (1.0 + polydispersity); }
};

}  // namespace shz
