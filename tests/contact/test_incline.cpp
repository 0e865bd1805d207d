// A sphere on an inclined plane (SPEC §8a): the wall contact with the engine's
// contact law must give rolling without slip, a = (5/7) g sin(theta), when
// tan(theta) <= (7/2) mu, and Coulomb sliding, a = g (sin(theta) - mu cos(theta)),
// above. Species B against a wall of its own material (mu = 0.2, threshold
// theta_c = atan(0.7) = 34.99 deg).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "contact/contact_law.hpp"
#include "contact/pair_params.hpp"
#include "contact/restitution_theory.hpp"
#include "core/constants.hpp"
#include "paper_species.hpp"

namespace shz {
namespace {

constexpr double kG = 9.81;

struct InclineRun {
  double accel = 0;         // fitted d(v . downhill)/dt after the transients
  double slip_speed = 0;    // |v_c| at the end: ~0 when rolling
  bool sliding_at_end = false;
};

// Plane through the origin with unit normal n = (sin t, 0, cos t); downhill
// direction (cos t, 0, -sin t); gravity along -z. The sphere starts at rest at
// the static Hertz overlap so that the normal direction starts in equilibrium.
InclineRun roll_down(double theta_deg, double t_end, double t_fit) {
  const Species B = test::species_B();
  const PairParams pp = make_pair_params(B.material, B.material, test::kPaperA_n);
  const double th = theta_deg * kPi / 180.0;
  const Vec3 n{std::sin(th), 0, std::cos(th)}, down{std::cos(th), 0, -std::sin(th)};
  const Vec3 g{0, 0, -kG};
  const double R = 0.5 * B.diameter;
  const double m = B.density * (kPi / 6.0) * B.diameter * B.diameter * B.diameter;
  const double I = 0.4 * m * R * R;
  // A twentieth of the Rayleigh time: the contact (period ~1.6 ms at this load)
  // is resolved by hundreds of steps, so the integration error is negligible.
  const double dt = 0.05 * rayleigh_time(B);

  const double xi0 = std::pow(m * kG * std::cos(th) / hertz_rho(pp.E_star, R), 2.0 / 3.0);
  SphereState s;
  s.R = R;
  s.x = (R - xi0) * n;
  Vec3 hist, acc = g, alpha;
  std::vector<double> ts, vs;
  InclineRun out;
  const long n_steps = static_cast<long>(t_end / dt);
  for (long k = 1; k <= n_steps; ++k) {
    // Velocity Verlet; the velocity-dependent contact force sees half-step velocities.
    s.x += dt * s.v + (0.5 * dt * dt) * acc;
    s.v += (0.5 * dt) * acc;
    s.w += (0.5 * dt) * alpha;
    const double xi = R - dot(s.x, n);
    const WallContactResult c = wall_contact(s, n, xi, Vec3{}, pp, hist, dt);
    hist = c.xi > 0 ? c.c.history : Vec3{};
    acc = g + c.c.force * (1.0 / m);
    alpha = c.torque * (1.0 / I);
    s.v += (0.5 * dt) * acc;
    s.w += (0.5 * dt) * alpha;
    const double t = k * dt;
    if (t >= t_fit) { ts.push_back(t); vs.push_back(dot(s.v, down)); }
    out.sliding_at_end = c.c.sliding;
  }
  // Least-squares slope of v(t).
  double mt = 0, mv = 0;
  for (size_t i = 0; i < ts.size(); ++i) { mt += ts[i]; mv += vs[i]; }
  mt /= ts.size();
  mv /= vs.size();
  double stv = 0, stt = 0;
  for (size_t i = 0; i < ts.size(); ++i) { stv += (ts[i] - mt) * (vs[i] - mv); stt += (ts[i] - mt) * (ts[i] - mt); }
  out.accel = stv / stt;
  out.slip_speed = norm(s.v - cross(R * s.w, n) - dot(s.v, n) * n);
  return out;
}

// The tangential spring oscillation (period ~1 ms) is damped by A_t within
// ~10 ms; fitting from 0.1 s leaves it far behind.
constexpr double kTEnd = 0.3, kTFit = 0.1;

TEST(Incline, RollsWithoutSlipBelowThreshold) {
  for (double deg : {10.0, 25.0}) {
    ASSERT_LT(std::tan(deg * kPi / 180), 3.5 * 0.2);
    const InclineRun r = roll_down(deg, kTEnd, kTFit);
    const double expect = 5.0 / 7.0 * kG * std::sin(deg * kPi / 180);
    EXPECT_NEAR(r.accel / expect, 1.0, 0.01) << deg << " deg";
    EXPECT_FALSE(r.sliding_at_end) << deg << " deg";
    EXPECT_LT(r.slip_speed, 1e-3 * expect * kTEnd) << deg << " deg";  // contact point at rest
  }
}

TEST(Incline, SlidesAboveThreshold) {
  for (double deg : {45.0, 60.0}) {
    ASSERT_GT(std::tan(deg * kPi / 180), 3.5 * 0.2);
    const InclineRun r = roll_down(deg, kTEnd, kTFit);
    const double th = deg * kPi / 180;
    const double expect = kG * (std::sin(th) - 0.2 * std::cos(th));
    EXPECT_NEAR(r.accel / expect, 1.0, 0.01) << deg << " deg";
    EXPECT_TRUE(r.sliding_at_end) << deg << " deg";
    EXPECT_GT(r.slip_speed, 0.1) << deg << " deg";
  }
}

}  // namespace
}  // namespace shz
