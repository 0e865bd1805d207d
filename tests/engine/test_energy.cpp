// An undamped, frictionless gas in a closed cylinder conserves energy.
#include <gtest/gtest.h>

#include <cstdio>

#include "engine_fixtures.hpp"

namespace shz {
namespace {

// Kinetic + gravitational + Hertz elastic energy ((2/5) rho xi^{5/2} per contact).
double total_energy(const Engine& e, double g, const PairTable& t) {
  const Particles& p = e.particles();
  double E = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    E += 0.5 * p.mass[i] * norm2(p.v[i]) + 0.5 * norm2(p.w[i]) / p.inv_inertia[i] + p.mass[i] * g * p.x[i].z;
  }
  const PairList& pl = e.pairs();
  for (std::size_t q = 0; q < pl.size(); ++q) {
    if (pl.overlap[q] <= 0) continue;
    const double Rs = effective_radius(p.radius[pl.a[q]], p.radius[pl.b[q]]);
    const double rho = 4.0 / 3.0 * t.pair(0, 0).E_star * std::sqrt(Rs);
    E += 0.4 * rho * std::pow(pl.overlap[q], 2.5);
  }
  const WallSet& w = e.walls();
  for (std::size_t i = 0; i < p.size(); ++i) {
    auto add_wall = [&](const WallTouch& wt) {
      if (wt.xi <= 0) return;
      const double rho = 4.0 / 3.0 * t.wall(0).E_star * std::sqrt(p.radius[i]);
      E += 0.4 * rho * std::pow(wt.xi, 2.5);
    };
    add_wall(w.floors[0].touch(p.x[i], p.radius[i]));
    add_wall(w.cylinders[0].touch(p.x[i], p.radius[i]));
  }
  return E;
}

TEST(EngineEnergy, FrictionlessElasticGasConservesEnergy) {
  const Material m = test::soft_material(0.0);
  const PairTable table = test::single_species_table(m, 0.0);  // A_n = 0: elastic
  const double Rc = 0.01;
  EngineConfig cfg;
  cfg.dt = 2e-5;  // ~ 1/60 of the Hertz contact time of these spheres at 0.3 m/s
  cfg.skin = 2e-4;
  Engine e(test::random_gas(200, 1.25e-3, Rc, 0.03, 0.3, 7), test::cylinder_walls(Rc), Wedge{}, table, cfg);
  e.run(1);
  const double E0 = total_energy(e, 9.81, table);
  long contacts_seen = 0;
  double worst = 0;
  for (int k = 0; k < 50; ++k) {
    e.run(200);
    contacts_seen += e.stats().contacts;
    worst = std::max(worst, std::abs(total_energy(e, 9.81, table) - E0) / E0);
  }
  std::printf("energy drift %.3g, contacts seen %ld\n", worst, contacts_seen);
  EXPECT_GT(contacts_seen, 50);  // the gas really collides (and hits the walls)
  // Velocity Verlet is symplectic: the energy error stays bounded at O(dt^2).
  // Measured: 1.3e-5 of the total; 1e-4 leaves room for other seeds, while a
  // missing force term or a wrong sign in the gather breaks it by orders of
  // magnitude.
  EXPECT_LT(worst, 1e-4);
}

}  // namespace
}  // namespace shz
