// Properties of the contact law of SPEC §2 that must hold for any parameters:
// sign of the normal force, the exact Hertz/Brilliantov value, the Luding
// rotation of the tangential history, the Coulomb cap, action = -reaction and
// no tangential force when the contact point does not slip.
#include <gtest/gtest.h>

#include <cmath>

#include "contact/contact_law.hpp"
#include "contact/pair_params.hpp"
#include "paper_species.hpp"

namespace shz {
namespace {

using test::kPaperA_n;
using test::species_B;

PairParams bb() { return make_pair_params(species_B().material, species_B().material, kPaperA_n); }

void expect_vec_near(const Vec3& a, const Vec3& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

// Two B spheres along x with overlap xi, i on the +x side so n = +x.
struct Pair {
  SphereState i, j;
};
Pair touching(double xi, double Ri = 1.5e-3, double Rj = 1.5e-3) {
  Pair p;
  p.i.R = Ri;
  p.j.R = Rj;
  p.i.x = {Ri + Rj - xi, 0, 0};
  return p;
}

TEST(ContactLaw, NormalForceNeverAttractive) {
  // Separating fast: the viscous term (3/2) A_n rho sqrt(xi) xi_dot with
  // xi_dot = -1 m/s outweighs rho xi^{3/2} at xi = 1 um (6.15e-6 > 1e-6).
  Pair p = touching(1e-6);
  p.i.v = {1.0, 0, 0};
  const PairContactResult r = sphere_contact(p.i, p.j, bb(), Vec3{}, 1e-6);
  ASSERT_GT(r.xi, 0);
  EXPECT_EQ(r.c.f_n, 0.0);
  EXPECT_EQ(r.c.force, Vec3{});
  // Any separation speed, any overlap: the force on i never points towards j.
  for (double v : {1e-3, 1e-2, 0.1, 10.0})
    for (double xi : {1e-9, 1e-7, 1e-5}) {
      Pair q = touching(xi);
      q.i.v = {v, 0, 0};
      const PairContactResult s = sphere_contact(q.i, q.j, bb(), Vec3{}, 1e-6);
      EXPECT_GE(s.c.f_n, 0.0);
      EXPECT_GE(s.c.force.x, 0.0);  // n = +x: never pulls i back towards j
    }
}

TEST(ContactLaw, HertzAndViscousValueExact) {
  const PairParams pp = bb();
  const double xi = 1e-5, R_star = 0.75e-3;
  const double rho = (4.0 / 3.0) * pp.E_star * std::sqrt(R_star);
  ContactKinematics k;
  k.n = {1, 0, 0};
  k.xi = xi;
  k.R_star = R_star;
  // At rest: pure Hertz, rho xi^{3/2} = (4/3)(5e6/1.68) sqrt(0.75e-3) (1e-5)^{3/2}.
  ContactForce f = contact_force(k, pp, Vec3{}, 1e-6);
  const double hertz = (4.0 / 3.0) * (5e6 / 1.68) * std::sqrt(0.75e-3) * std::pow(1e-5, 1.5);
  EXPECT_NEAR(f.f_n, hertz, 1e-13 * hertz);
  expect_vec_near(f.force, {hertz, 0, 0}, 1e-13 * hertz);
  // Approaching at 0.1 m/s (v_c . n = -0.1 -> xi_dot = +0.1): Brilliantov term added.
  k.v_c = {-0.1, 0, 0};
  f = contact_force(k, pp, Vec3{}, 1e-6);
  const double visc = 1.5 * kPaperA_n * rho * std::sqrt(xi) * 0.1;
  EXPECT_NEAR(f.f_n, hertz + visc, 1e-13 * (hertz + visc));
  EXPECT_EQ(f.f_t, Vec3{});
}

TEST(ContactLaw, WallUsesParticleRadius) {
  // Wall contact: R* = R_i (SPEC §3), so rho = (4/3) E* sqrt(R_i).
  const PairParams pp = bb();
  SphereState s;
  s.R = 1.5e-3;
  const WallContactResult w = wall_contact(s, {0, 0, 1}, 2e-6, Vec3{}, pp, Vec3{}, 1e-6);
  const double expect = (4.0 / 3.0) * pp.E_star * std::sqrt(1.5e-3) * std::pow(2e-6, 1.5);
  EXPECT_NEAR(w.c.f_n, expect, 1e-13 * expect);
  EXPECT_NEAR(w.c.force.z, expect, 1e-13 * expect);
  EXPECT_EQ(wall_contact(s, {0, 0, 1}, -1e-9, Vec3{}, pp, Vec3{}, 1e-6).c.f_n, 0.0);
}

TEST(ContactLaw, ProjectHistoryKeepsMagnitudeInNewPlane) {
  const Vec3 h{0, 3, 0};  // tangential for n = x
  for (double deg : {1.0, 10.0, 45.0, 80.0}) {
    const double a = deg * 3.14159265358979323846 / 180.0;
    const Vec3 n2{std::cos(a), std::sin(a), 0};  // contact rolled about z
    const Vec3 p = project_history(h, n2);
    EXPECT_NEAR(dot(p, n2), 0.0, 1e-14);
    EXPECT_NEAR(norm(p), 3.0, 1e-14);
    EXPECT_GT(dot(p, h), 0.0);  // still points the same way
  }
  // Oblique tilt out of the plane in a general direction.
  const Vec3 n3 = Vec3{0.9, 0.3, 0.2} * (1.0 / std::sqrt(0.94));
  const Vec3 h3{0, 2, -1};
  const Vec3 p3 = project_history(h3, n3);
  EXPECT_NEAR(dot(p3, n3), 0.0, 1e-14);
  EXPECT_NEAR(norm(p3), std::sqrt(5.0), 1e-14);
  // Already tangential: unchanged; parallel to n: nothing tangential is left.
  expect_vec_near(project_history(h, {1, 0, 0}), h, 1e-15);
  EXPECT_EQ(project_history(Vec3{2, 0, 0}, {1, 0, 0}), Vec3{});
  EXPECT_EQ(project_history(Vec3{}, n3), Vec3{});
}

TEST(ContactLaw, HistoryRotatesWithContactInsideForceCall) {
  // No slip velocity, cap far away: the returned force is the stored one,
  // rotated into the new tangent plane with its magnitude kept.
  const PairParams pp = bb();
  ContactKinematics k;
  const double a = 0.2;
  k.n = {std::cos(a), std::sin(a), 0};
  k.xi = 1e-5;
  k.R_star = 0.75e-3;
  const Vec3 h{0, 1e-4, 0};  // |h| << mu F_n ~ 0.2 * 0.0306 N
  const ContactForce f = contact_force(k, pp, h, 1e-6);
  EXPECT_FALSE(f.sliding);
  EXPECT_NEAR(norm(f.f_t), 1e-4, 1e-16);
  EXPECT_NEAR(dot(f.f_t, k.n), 0.0, 1e-18);
  expect_vec_near(f.history, f.f_t, 1e-18);
}

TEST(ContactLaw, StickingIsSpringPlusDashpot) {
  const PairParams pp = bb();
  ContactKinematics k;
  k.n = {1, 0, 0};
  k.xi = 1e-5;
  k.R_star = 0.75e-3;
  k.v_c = {0, 1e-4, 0};
  const double dt = 1e-6;
  const ContactForce f = contact_force(k, pp, Vec3{}, dt);
  const double sRx = std::sqrt(k.R_star * k.xi);
  const double k_t = 8.0 * pp.G_star * sRx;
  EXPECT_FALSE(f.sliding);
  EXPECT_NEAR(f.history.y, -k_t * dt * 1e-4, 1e-20);
  EXPECT_NEAR(f.f_t.y, -(k_t * dt + pp.A_t * sRx) * 1e-4, 1e-18);
}

TEST(ContactLaw, CoulombCapSlidingAndHistoryReset) {
  const PairParams pp = bb();
  ContactKinematics k;
  k.n = {1, 0, 0};
  k.xi = 1e-5;
  k.R_star = 0.75e-3;
  k.v_c = {0, 0.5, -0.2};  // fast slip
  const Vec3 old{0, 0.3, 0.1};  // big stored force, already above the cap
  const ContactForce f = contact_force(k, pp, old, 1e-6);
  EXPECT_TRUE(f.sliding);
  EXPECT_NEAR(norm(f.f_t), pp.mu * f.f_n, 1e-13 * pp.mu * f.f_n);
  EXPECT_EQ(f.history, f.f_t);  // the spring is reset to the capped force
  EXPECT_NEAR(dot(f.f_t, k.n), 0.0, 1e-18);
  expect_vec_near(f.force, f.f_n * k.n + f.f_t, 1e-18);
  // The cap also holds for a fresh contact driven hard.
  const ContactForce g = contact_force(k, pp, Vec3{}, 1e-3);
  EXPECT_TRUE(g.sliding);
  EXPECT_NEAR(norm(g.f_t), pp.mu * g.f_n, 1e-13 * pp.mu * g.f_n);
  EXPECT_LT(dot(g.f_t, k.v_c), 0.0);  // opposes the slip
}

TEST(ContactLaw, ActionReactionAndTorques) {
  const PairParams pp = make_pair_params(test::species_A().material, species_B().material, kPaperA_n);
  SphereState i, j;
  i.R = 1.25e-3;
  j.R = 1.5e-3;
  j.x = {0.1, -0.2, 0.05};
  const Vec3 dir = Vec3{0.6, 0.64, 0.48};  // unit
  i.x = j.x + (i.R + j.R - 3e-5) * dir;
  i.v = {0.01, -0.02, 0.005};
  j.v = {-0.004, 0.01, 0.02};
  i.w = {3, -1, 2};
  j.w = {-2, 4, 1};
  const Vec3 h{1e-6, -2e-6, 0.5e-6};
  const double dt = 1e-5;
  const PairContactResult r = sphere_contact(i, j, pp, h, dt);
  ASSERT_GT(r.xi, 0);
  ASSERT_GT(norm(r.c.f_t), 0.0);
  // Seen from j: normal and history flip sign.
  const PairContactResult s = sphere_contact(j, i, pp, -h, dt);
  const double tol = 1e-15 * norm(r.c.force);
  expect_vec_near(s.c.force, -r.c.force, tol);
  expect_vec_near(s.c.history, -r.c.history, tol);
  EXPECT_EQ(s.c.sliding, r.c.sliding);
  const Vec3 n = (i.x - j.x) * (1.0 / norm(i.x - j.x));
  const double ttol = 1e-15 * i.R * norm(r.c.force);
  expect_vec_near(r.torque_i, (-i.R) * cross(n, r.c.f_t), ttol);
  expect_vec_near(r.torque_j, (-j.R) * cross(n, r.c.f_t), ttol);
  expect_vec_near(s.torque_i, r.torque_j, ttol);
  expect_vec_near(s.torque_j, r.torque_i, ttol);
  // Torque = lever (contact point - centre = -R_i n) x total force.
  expect_vec_near(r.torque_i, cross((-i.R) * n, r.c.force), ttol);
}

TEST(ContactLaw, PureRollingGivesNoTangentialForce) {
  const PairParams pp = bb();
  // Counter-rotating "gears": R_i w_i + R_j w_j = 0, so v_c = 0.
  Pair p = touching(1e-5, 1.25e-3, 1.5e-3);
  p.i.w = {0, 0, 6.0};
  p.j.w = {0, 0, -6.0 * 1.25 / 1.5};
  PairContactResult r = sphere_contact(p.i, p.j, pp, Vec3{}, 1e-6);
  ASSERT_GT(r.c.f_n, 0);
  EXPECT_NEAR(norm(r.c.f_t), 0.0, 1e-18);
  EXPECT_NEAR(norm(r.torque_i), 0.0, 1e-21);
  EXPECT_FALSE(r.c.sliding);
  // Rolling along j: v_i = R_i w_i x n with v_i tangential.
  Pair q = touching(1e-5);
  q.i.v = {0, 0.05, 0};
  q.i.w = {0, 0, 0.05 / q.i.R};
  r = sphere_contact(q.i, q.j, pp, Vec3{}, 1e-6);
  EXPECT_NEAR(norm(r.c.f_t), 0.0, 1e-18);
}

TEST(ContactLaw, OpenContactGivesNothing) {
  Pair p = touching(-1e-6);
  p.i.v = {-1, 0, 0};
  const PairContactResult r = sphere_contact(p.i, p.j, bb(), Vec3{1, 1, 1}, 1e-6);
  EXPECT_LE(r.xi, 0.0);
  EXPECT_EQ(r.c.force, Vec3{});
  EXPECT_EQ(r.c.history, Vec3{});  // the caller erases the stored history
}

}  // namespace
}  // namespace shz
