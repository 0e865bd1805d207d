#pragma once
// Small hand-built systems for engine tests.
#include <algorithm>
#include <cmath>

#include "contact/pair_params.hpp"
#include "core/rng.hpp"
#include "engine/engine.hpp"

namespace shz::test {

// A wedge of `deg` degrees (360: the full cell).
inline Wedge wedge_of(double deg) {
  Wedge w;
  w.angle = deg * kPi / 180;
  return w;
}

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

// Like random_gas, but at rest, in an annulus (an inner radius, to keep
// clear of the wedge's axis) and packed closer. Non-overlapping spheres of radius R +- 5 % (centres at least 2.12 R apart,
// so that many gaps fall below the skin) at radii [r0, r1) and heights
// (R, zmax) of a sector, placed one by one at random: keep the volume
// fraction of the 1.06 R exclusion spheres well below the ~38 % where such
// a placement jams.
inline Particles random_bed(int n, double R, double r0, double r1, double zmax, double sector, std::uint64_t seed) {
  Particles p;
  Rng rng(seed);
  while (static_cast<int>(p.size()) < n) {
    const double r = std::sqrt(rng.uniform(r0 * r0, r1 * r1));
    const double th = rng.uniform(0, sector);
    const Vec3 x{r * std::cos(th), r * std::sin(th), rng.uniform(R, zmax - R)};
    bool ok = true;
    for (std::size_t j = 0; j < p.size() && ok; ++j) ok = norm(p.x[j] - x) > 2.12 * R;
    if (ok) p.add(static_cast<std::int64_t>(p.size()), 0, R * rng.uniform(0.95, 1.05), 1017, x);
  }
  return p;
}

// A gas of n spheres (radius 1.2 mm, up to 0.3 m/s) in a closed cylinder of
// radius rc, under 200 m/s^2 of gravity, its floor turning at floor_omega:
// it settles into a sheared packing whose contacts have springs, and
// rebuilds its list every ~100 steps.
struct ShearedGas {
  Particles p;
  WallSet walls;
  PairTable table = single_species_table(soft_material(0.3), 4.1e-6);
  EngineConfig cfg;
  ShearedGas(int n, std::uint64_t seed, double rc = 0.015, double floor_omega = 5)
      : p(random_gas(n, 1.2e-3, rc, 0.03, 0.3, seed)), walls(cylinder_walls(rc)) {
    cfg.dt = 2e-6;
    cfg.skin = 2e-4;
    cfg.gravity = {0, 0, -200};
    walls.floors[0].omega_inner = walls.floors[0].omega_outer = floor_omega;
  }
  Engine engine() const { return Engine(p, walls, Wedge{}, table, cfg); }
};

// A saved state (Engine::save) with its pair list reversed: the same pairs,
// out of the generator order every list the engine builds is in.
inline DataBundle with_pairs_reversed(DataBundle b) {
  for (const char* k : {"engine/pair_a", "engine/pair_b", "engine/pair_image"}) {
    auto& v = b.i64.at(k);
    std::reverse(v.begin(), v.end());
  }
  for (const char* k : {"engine/pair_history", "engine/pair_force", "engine/pair_nxf"}) {
    auto& v = b.f64.at(k);  // Vec3 arrays: x, y, z per pair
    const std::size_t np = v.size() / 3;
    std::vector<double> r(v.size());
    for (std::size_t q = 0; q < np; ++q)
      for (int c = 0; c < 3; ++c) r[3 * q + c] = v[3 * (np - 1 - q) + c];
    v.swap(r);
  }
  std::reverse(b.f64.at("engine/pair_overlap").begin(), b.f64.at("engine/pair_overlap").end());
  return b;
}

}  // namespace shz::test
