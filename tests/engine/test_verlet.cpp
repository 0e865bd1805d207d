// The velocity-Verlet step (engine/verlet.hpp): exact for a constant force
// (x = x0 + v0 t + a t^2 / 2, to rounding), and the particle loop's fused
// close-and-open (the same half kick twice, then the drift) gives the bits
// of a separate close and open.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/verlet.hpp"

namespace shz {
namespace {

TEST(Verlet, ConstantForceIsIntegratedExactly) {
  const double dt = 1e-3, h = dt / 2, m = 2.0, inv_I = 4.0;
  const Vec3 f{0.2, -0.4, -19.62}, t{0, 0, 0.5};
  verlet::FreeParticle s{{0.01, 0.02, 0.3}, {0.1, 0, 0.5}, {0, 0, 1}};
  const verlet::FreeParticle s0 = s;
  const int steps = 1000;
  for (int k = 0; k < steps; ++k) {
    const verlet::HalfKick kick = verlet::half_kick(h, 1 / m, inv_I, f, t);
    verlet::open_step(s, kick, dt);
    verlet::kick(s, kick);  // the forces do not change
  }
  const double T = steps * dt;
  const Vec3 a = (1 / m) * f;
  const Vec3 x = s0.x + T * s0.v + (0.5 * T * T) * a;
  // Rounding of 1 000 steps: a few 1e-16 per step, relative to ~1 m.
  EXPECT_NEAR(s.x.x, x.x, 1e-12);
  EXPECT_NEAR(s.x.y, x.y, 1e-12);
  EXPECT_NEAR(s.x.z, x.z, 1e-12);
  EXPECT_NEAR(s.v.z, s0.v.z + T * a.z, 1e-12);
  EXPECT_NEAR(s.w.z, s0.w.z + T * inv_I * t.z, 1e-12);
}

TEST(Verlet, FusedCloseAndOpenGivesTheBitsOfSeparateOnes) {
  const double dt = 2e-5, h = dt / 2;
  const Vec3 f{1e-3, -2e-3, 0.7}, t{3e-7, 1e-7, -2e-7};
  verlet::FreeParticle a{{0.01, -0.02, 0.03}, {0.1, 0.2, -0.3}, {4, -5, 6}};
  verlet::FreeParticle b = a;
  // Separate: close the step on f, t; the next step opens with a half kick
  // recomputed from the stored f, t, then drifts.
  verlet::kick(a, verlet::half_kick(h, 1 / 3e-6, 1 / 4e-12, f, t));
  verlet::open_step(a, verlet::half_kick(h, 1 / 3e-6, 1 / 4e-12, f, t), dt);
  // Fused: one half kick, applied twice, then the drift.
  const verlet::HalfKick k = verlet::half_kick(h, 1 / 3e-6, 1 / 4e-12, f, t);
  verlet::kick(b, k);
  verlet::open_step(b, k, dt);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.v, b.v);
  EXPECT_EQ(a.w, b.w);
  // And not a no-op.
  EXPECT_NE(a.x.z, 0.03);
}

}  // namespace
}  // namespace shz
