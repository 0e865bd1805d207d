#pragma once
// Pair parameters and mixing rules (SPEC §1). Everything that depends only on
// the two materials is precomputed here; R* depends on the actual radii of a
// contact and is formed per contact.
#include <cmath>
#include <vector>

#include "contact/material.hpp"

namespace shz {

struct PairParams {
  double E_star = 0;  // ((1-nu_i^2)/E_i + (1-nu_j^2)/E_j)^-1
  double G_star = 0;  // ((2-nu_i)/G_i + (2-nu_j)/G_j)^-1
  double mu = 0;      // 2 (1/mu_i + 1/mu_j)^-1, 0 if either is 0
  double A_n = 0;     // normal dissipative constant [s]
  double A_t = 0;     // tangential dissipative constant, 2 A_n E* [Pa s]
};

inline double effective_modulus(const Material& a, const Material& b) {
  return 1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
}
inline double effective_shear_modulus(const Material& a, const Material& b) {
  return 1.0 / ((2.0 - a.poisson_ratio) / a.shear_modulus() + (2.0 - b.poisson_ratio) / b.shear_modulus());
}
// Harmonic-mean friction (SPEC §1): equals mu for identical materials.
inline double mixed_friction(double mu_i, double mu_j) {
  if (mu_i <= 0 || mu_j <= 0) return 0.0;
  return 2.0 / (1.0 / mu_i + 1.0 / mu_j);
}
inline PairParams make_pair_params(const Material& a, const Material& b, double A_n) {
  PairParams p;
  p.E_star = effective_modulus(a, b);
  p.G_star = effective_shear_modulus(a, b);
  p.mu = mixed_friction(a.friction, b.friction);
  p.A_n = A_n;
  p.A_t = 2.0 * A_n * p.E_star;  // Parteli & Poeschel 2016
  return p;
}
template <class T>
inline T effective_radius(const T& Ri, const T& Rj) { return Ri * Rj / (Ri + Rj); }

// Dense table of pair parameters for n species, plus one wall entry per species.
class PairTable {
 public:
  PairTable() = default;
  PairTable(int n) : n_(n), pp_(static_cast<size_t>(n) * n), wall_(n) {}
  int size() const { return n_; }
  PairParams& pair(int i, int j) { return pp_[static_cast<size_t>(i) * n_ + j]; }
  const PairParams& pair(int i, int j) const { return pp_[static_cast<size_t>(i) * n_ + j]; }
  PairParams& wall(int i) { return wall_[i]; }
  const PairParams& wall(int i) const { return wall_[i]; }

 private:
  int n_ = 0;
  std::vector<PairParams> pp_;
  std::vector<PairParams> wall_;
};

}  // namespace shz
