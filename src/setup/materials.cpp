#include "setup/materials.hpp"

#include <cmath>

#include "contact/restitution_theory.hpp"
#include "core/constants.hpp"

namespace shz {

Material wall_material_for(const Species& s, const WallMaterialParams& w) {
  Material m = s.material;
  if (w.youngs_modulus) m.youngs_modulus = *w.youngs_modulus;
  if (w.poisson_ratio) m.poisson_ratio = *w.poisson_ratio;
  if (w.friction) m.friction = *w.friction;
  return m;
}

namespace {
double A_n_for_pair(const Species& a, const Species& b, const ContactParams& c, double default_speed, bool wall) {
  if (!c.restitution) return c.A_n;
  const double Ra = 0.5 * a.diameter, Rb = 0.5 * b.diameter;
  const double ma = a.density * 4.0 / 3.0 * kPi * Ra * Ra * Ra;
  const double mb = b.density * 4.0 / 3.0 * kPi * Rb * Rb * Rb;
  const double R_star = wall ? Ra : effective_radius(Ra, Rb);
  const double m_eff = wall ? ma : ma * mb / (ma + mb);
  const double E_star = effective_modulus(a.material, b.material);
  const double rho = 4.0 / 3.0 * E_star * std::sqrt(R_star);
  return A_n_for_restitution(*c.restitution, rho, m_eff, c.restitution_speed.value_or(default_speed));
}
}  // namespace

PairTable build_pair_table(const std::vector<Species>& species, const ContactParams& c, const WallMaterialParams& w,
                           double default_speed) {
  const int n = static_cast<int>(species.size());
  PairTable t(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j)
      t.pair(i, j) = make_pair_params(species[i].material, species[j].material,
                                      A_n_for_pair(species[i], species[j], c, default_speed, false));
    Species wall = species[i];
    wall.material = wall_material_for(species[i], w);
    t.wall(i) = make_pair_params(species[i].material, wall.material,
                                 A_n_for_pair(species[i], wall, c, default_speed, true));
  }
  return t;
}

}  // namespace shz
