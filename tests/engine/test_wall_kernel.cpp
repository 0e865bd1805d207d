// The wall kernel (engine/wall_kernel.hpp) against the scalar geometry and
// law it vectorises: FloorPlane/AxialCylinder::touch (geometry/walls.hpp)
// and wall_contact (contact/contact_law.hpp), whose physics the contact-law
// and incline tests check against theory. For particles scattered around a
// split floor, an outer and an inner cylinder (touching, apart, on the axis,
// glued), every width must list exactly the touching free particles and give
// the scalar functions' bits.
#include <gtest/gtest.h>

#include <cstring>

#include "contact/contact_law.hpp"
#include "core/rng.hpp"
#include "engine/particles.hpp"
#include "engine/wall_kernel.hpp"

namespace shz {
namespace {

struct Scene {
  WallSet walls;
  Particles p;
  std::array<std::vector<Vec3>, 4> history;
  PairTable table{2};
};

Scene make_scene() {
  Scene s;
  FloorPlane f;
  f.z0 = 0.001;
  f.split_radius = 0.02;
  f.omega_inner = 0.5;
  f.omega_outer = 0;
  s.walls.floors.push_back(f);
  AxialCylinder outer;
  outer.radius = 0.03;
  outer.contain_inside = true;
  outer.omega = 0.3;
  AxialCylinder inner;
  inner.radius = 0.004;
  inner.contain_inside = false;
  s.walls.cylinders = {outer, inner};
  const Material a{50e3, 0.4, 0.3}, b{5e6, 0.45, 0.2};
  s.table.wall(0) = make_pair_params(a, a, 3e-6);
  s.table.wall(1) = make_pair_params(b, b, 4e-6);
  Rng rng(11);
  for (int k = 0; k < 1003; ++k) {  // not a multiple of any width: the tails run too
    const double R = rng.uniform(1e-3, 1.4e-3);
    // Radii across both cylinders' reach, heights across the floor's.
    const double r = k == 5 ? 0.0 : rng.uniform(0.0, 0.0305);
    const double th = rng.uniform(0, 6.283185307179586);
    s.p.add(k, k % 2, R, 1000, {r * std::cos(th), r * std::sin(th), rng.uniform(0.0, 0.004)});
    s.p.v.back() = {rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1)};
    s.p.w.back() = {rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(-50, 50)};
    if (k % 17 == 3) s.p.motion.back() = static_cast<std::uint8_t>(Motion::GluedRotating);
  }
  // Old springs up to ~0.02 N (near the Coulomb limit of the deeper
  // contacts, so that some slide), every third one zero (a contact that starts).
  for (auto& h : s.history) {
    h.resize(s.p.size());
    for (std::size_t i = 0; i < h.size(); ++i)
      if (i % 3 != 0) h[i] = {rng.uniform(-0.02, 0.02), rng.uniform(-0.02, 0.02), rng.uniform(-0.02, 0.02)};
  }
  return s;
}

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same(const Vec3& a, double x, double y, double z) { return same(a.x, x) && same(a.y, y) && same(a.z, z); }

TEST(WallKernel, EveryWidthGivesTheScalarContactsAndBits) {
  const Scene s = make_scene();
  const double dt = 1e-5;
  const long n = static_cast<long>(s.p.size());
  const int nf = static_cast<int>(s.walls.floors.size());
  int tried = 0;
  for (PairKernel k : {PairKernel::Scalar, PairKernel::SSE2, PairKernel::AVX2, PairKernel::AVX512}) {
    if (!pair_kernel_supported(k)) continue;
    ++tried;
    for (int wi = 0; wi < s.walls.count(); ++wi) {
      // The whole range, and one that starts and ends off the packs' grid.
      for (long p0 : {0L, 7L}) {
        const long p1 = p0 == 0 ? n : n - 3;
        WallContacts out;
        WallKernelArgs a;
        a.walls = &s.walls;
        a.wall = wi;
        a.x = s.p.x.data();
        a.v = s.p.v.data();
        a.w = s.p.w.data();
        a.radius = s.p.radius.data();
        a.motion = s.p.motion.data();
        a.species = s.p.species.data();
        a.history = s.history[wi].data();
        a.table = &s.table.wall(0);
        a.n_species = s.table.size();
        a.dt = dt;
        a.p0 = p0;
        a.p1 = p1;
        a.out = &out;
        wall_kernel_function(k)(a);
        long e = 0, apart = 0, sliding = 0;
        for (long i = p0; i < p1; ++i) {
          const WallTouch wt = wi < nf ? s.walls.floors[wi].touch(s.p.x[i], s.p.radius[i])
                                       : s.walls.cylinders[wi - nf].touch(s.p.x[i], s.p.radius[i]);
          if (s.p.motion[i] != static_cast<std::uint8_t>(Motion::Free) || wt.xi <= 0) {
            ++apart;
            continue;
          }
          ASSERT_LT(e, out.n) << pair_kernel_name(k) << " wall " << wi;
          ASSERT_EQ(out.particle[e], i) << pair_kernel_name(k) << " wall " << wi;
          const SphereState st{s.p.x[i], s.p.v[i], s.p.w[i], s.p.radius[i]};
          const WallContactResult r =
              wall_contact(st, wt.n, wt.xi, wt.v_wall, s.table.wall(s.p.species[i]), s.history[wi][i], dt);
          sliding += r.c.sliding;
          using C = WallContacts;
          EXPECT_TRUE(same(r.c.force, out.out[C::FX][e], out.out[C::FY][e], out.out[C::FZ][e]))
              << pair_kernel_name(k) << " wall " << wi << " particle " << i;
          EXPECT_TRUE(same(r.torque, out.out[C::TX][e], out.out[C::TY][e], out.out[C::TZ][e]))
              << pair_kernel_name(k) << " wall " << wi << " particle " << i;
          EXPECT_TRUE(same(r.c.history, out.out[C::HX][e], out.out[C::HY][e], out.out[C::HZ][e]))
              << pair_kernel_name(k) << " wall " << wi << " particle " << i;
          EXPECT_TRUE(same(wt.point.x, out.out[C::PX][e]) && same(wt.point.y, out.out[C::PY][e]))
              << pair_kernel_name(k) << " wall " << wi << " particle " << i;
          ++e;
        }
        EXPECT_EQ(out.n, e) << pair_kernel_name(k) << " wall " << wi;
        // Meaningful only with contacts, sliding and sticking ones, and particles apart.
        EXPECT_GT(e, 20) << "wall " << wi;
        EXPECT_GT(sliding, 0) << "wall " << wi;
        EXPECT_LT(sliding, e) << "wall " << wi;
        EXPECT_GT(apart, 20) << "wall " << wi;
      }
    }
  }
  EXPECT_GE(tried, 1);
}

}  // namespace
}  // namespace shz
