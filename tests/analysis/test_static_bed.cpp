// A settled static bed: the coarse-grained vertical stress equals the weight
// of the material above, sigma_zz(z) = int_z^inf rho g dz' (SPEC §6 check).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "analysis/cg_grid.hpp"
#include "analysis/coarse_grainer.hpp"
#include "contact/restitution_theory.hpp"
#include "core/rng.hpp"
#include "setup/insertion.hpp"
#include "setup/materials.hpp"
#include "setup/preparation.hpp"
#include "setup/shear_cell.hpp"

namespace shz {
namespace {

Snapshot snapshot_of(const Engine& e) {
  Snapshot s;
  const Particles& p = e.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    s.particles.x.push_back(p.x[i]);
    s.particles.v.push_back(p.v[i]);
    s.particles.w.push_back(p.w[i]);
    s.particles.radius.push_back(p.radius[i]);
    s.particles.mass.push_back(p.mass[i]);
    s.particles.species.push_back(p.species[i]);
    s.particles.fixed.push_back(p.motion[i]);
  }
  e.for_each_contact([&](int i, int j, const Vec3& f, const Vec3& a, const Vec3& b) {
    s.contacts.force.push_back(f);
    s.contacts.a.push_back(a);
    s.contacts.b.push_back(b);
    s.contacts.i.push_back(i);
    s.contacts.j.push_back(j);
  });
  return s;
}

TEST(StaticBedSlow, VerticalStressEqualsOverburden) {
  // Soft species only (cheap time step), a full cylinder of R = 25 mm. The
  // walls are frictionless: with wall friction the walls carry part of the
  // weight (Janssen screening) and sigma_zz falls below the overburden near
  // them; without it the vertical balance holds exactly at every radius.
  Species a{"A", 2.5e-3, 0.08, 1017, {50e3, 0.40, 0.005}};
  const std::vector<Species> sp = {a, a};
  CellParams cp;
  cp.outer_radius = 0.025;
  cp.split_radius = 0.02;
  const ShearCell cell = make_shear_cell(cp, 3e-3);
  Rng rng(11);
  InsertionResult ins = insert_random(cell, sp, SampleCounts{1500, 0}, 0.3, rng);
  WallMaterialParams walls;
  walls.friction = 0.0;
  EngineConfig ec;
  ec.dt = 0.15 * rayleigh_time(a);
  ec.skin = 3e-4;
  Engine e(std::move(ins.particles), cell.walls(), cell.wedge, build_pair_table(sp, ContactParams{}, walls, 0.02), ec);
  e.set_damping(settling_damping_rate(9.81, 0.1));
  for (int k = 0; k < 200 && !(e.time() > 0.3 && settling_measure(e, 9.81) < 1e-7); ++k) e.run(200);
  ASSERT_LT(settling_measure(e, 9.81), 1e-6) << "bed did not settle";
  e.set_damping(0);
  e.run(2);  // forces without the settling drag
  const double H = measure_filling_height(e.particles(), cell, 2.5e-3);
  AnalysisParams ap;
  ap.width = 1.25e-3;
  ap.grid = 1e-3;
  ap.samples = 1;
  CoarseGrainer cg(ap, cell_grid(0, cp.outer_radius, H, cell.wedge.angle, ap));
  cg.accumulate(snapshot_of(e));
  const CgFields f = cg.finalize();
  const auto& rho = f.at("density");
  const auto& szz = f.at("sigma_contact_zz");
  // Bulk columns: away from the axis (1/r weight noise) and the outer wall.
  int checked = 0;
  double worst = 0;
  for (std::size_t iz = 0; iz < f.nz; ++iz) {
    const double z = f.z[iz];
    if (z < 3e-3 || z > H - 4e-3) continue;
    double s_sum = 0, w_sum = 0;
    int n = 0;
    for (std::size_t ir = 0; ir < f.nr; ++ir) {
      if (f.r[ir] < 6e-3 || f.r[ir] > cp.outer_radius - 5e-3) continue;
      double over = 0;  // int_z^top rho g dz' at this radius (midpoint rule on the grid)
      for (std::size_t jz = iz; jz < f.nz; ++jz) over += rho[f.index(ir, jz)] * 9.81 * f.spacing * (jz == iz ? 0.5 : 1.0);
      s_sum += szz[f.index(ir, iz)];
      w_sum += over;
      ++n;
    }
    ASSERT_GT(n, 0);
    worst = std::max(worst, std::abs(s_sum / w_sum - 1.0));
    ++checked;
  }
  std::printf("H = %.4g m, %d heights, worst relative deviation %.3g, settled at t = %.3g s\n", H, checked, worst, e.time());
  EXPECT_GE(checked, 3);  // a ~10 mm bed: heights 3..6 mm lie in the bulk
  EXPECT_LT(worst, 0.05);  // SPEC §6 / issue: within 5 % away from the walls
}

}  // namespace
}  // namespace shz
