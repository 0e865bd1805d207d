#pragma once
// Synthetic particle sets with known continuum fields, for the analysis tests.
#include <cmath>
#include <functional>

#include "analysis/sample_view.hpp"
#include "core/constants.hpp"
#include "core/rng.hpp"

namespace shz::test {

inline void push_particle(ParticleSample& p, Vec3 x, Vec3 v, double radius, double mass, int species) {
  p.x.push_back(x);
  p.v.push_back(v);
  p.w.push_back({});
  p.radius.push_back(radius);
  p.mass.push_back(mass);
  p.species.push_back(species);
  p.fixed.push_back(0);
}

inline Vec3 cyl(double r, double th, double z) { return {r * std::cos(th), r * std::sin(th), z}; }

// n particles uniformly distributed in the volume of the annulus
// [r1, r2] x [z1, z2] of a wedge of angle alpha; azimuths spill 0.02 rad past
// both wedge edges, as periodic images do. Random radii and masses.
inline ParticleSample random_annulus(Rng& rng, std::size_t n, double r1, double r2, double z1, double z2, double alpha) {
  ParticleSample p;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = std::sqrt(r1 * r1 + rng.uniform() * (r2 * r2 - r1 * r1));
    const double th = rng.uniform(-0.02, alpha + 0.02), z = rng.uniform(z1, z2);
    const double R = rng.uniform(1.15e-3, 1.6e-3);
    push_particle(p, cyl(r, th, z), {}, R, 1017 * 4.0 / 3.0 * kPi * R * R * R, rng.uniform() < 0.5 ? 0 : 1);
  }
  return p;
}

// A quasi-continuum: point masses on a regular (r, z) lattice of spacing `step`
// (much finer than the kernel), each carrying the mass of its ring element
// rho0 alpha r step^2, so the density is uniform rho0 and kernel sums are
// accurate quadratures of the continuum integrals (no sampling noise).
// velocity(x) gives each particle's velocity.
inline ParticleSample ring_lattice(double r1, double r2, double z1, double z2, double step, double alpha, double rho0,
                                   const std::function<Vec3(const Vec3&)>& velocity) {
  ParticleSample p;
  const int nr = static_cast<int>(std::lround((r2 - r1) / step)), nz = static_cast<int>(std::lround((z2 - z1) / step));
  std::size_t k = 0;
  for (int j = 0; j < nz; ++j)
    for (int i = 0; i < nr; ++i, ++k) {
      const double r = r1 + (i + 0.5) * step, z = z1 + (j + 0.5) * step;
      const double th = std::fmod(2.399963229728653 * static_cast<double>(k), alpha);  // golden angle, spread
      const Vec3 x = cyl(r, th, z);
      push_particle(p, x, velocity(x), 0.25 * step, rho0 * alpha * r * step * step, static_cast<int>(k % 2));
    }
  return p;
}

}  // namespace shz::test
