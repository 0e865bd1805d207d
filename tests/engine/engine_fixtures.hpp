#pragma once
// Small hand-built systems for engine tests.
#include <cmath>

#include "contact/pair_params.hpp"
#include "core/rng.hpp"
#include "engine/engine.hpp"

namespace shz::test {

inline Material soft_material(double mu = 0.005) { return {50e3, 0.4, mu}; }

inline PairTable single_species_table(const Material& m, double A_n) {
  PairTable t(1);
  t.pair(0, 0) = make_pair_params(m, m, A_n);
  t.wall(0) = make_pair_params(m, m, A_n);
  return t;
}

// Walls of a closed-bottom cylinder of radius R (no split, nothing moving).
inline WallSet cylinder_walls(double R) {
  WallSet w;
  FloorPlane f;
  f.split_radius = R;
  w.floors.push_back(f);
  AxialCylinder c;
  c.radius = R;
  c.contain_inside = true;
  w.cylinders.push_back(c);
  return w;
}

// A random dilute gas of n spheres in a cylinder of radius Rc, heights (R, zmax).
inline Particles random_gas(int n, double Rp, double Rc, double zmax, double speed, std::uint64_t seed,
                            double wedge = 0) {
  Particles p;
  Rng rng(seed);
  int k = 0;
  while (k < n) {
    const double r = std::sqrt(rng.uniform()) * (Rc - Rp);
    const double th = wedge > 0 ? rng.uniform(0, wedge) : rng.uniform(0, 6.283185307179586);
    const Vec3 x{r * std::cos(th), r * std::sin(th), rng.uniform(Rp, zmax - Rp)};
    bool ok = true;
    for (std::size_t j = 0; j < p.size() && ok; ++j) ok = norm(p.x[j] - x) > 2.2 * Rp;
    if (!ok) continue;
    p.add(k, 0, Rp * rng.uniform(0.95, 1.05), 1017, x);
    p.v.back() = {rng.uniform(-speed, speed), rng.uniform(-speed, speed), rng.uniform(-speed, speed)};
    ++k;
  }
  return p;
}

}  // namespace shz::test
