// Head-on collisions integrated with the engine's contact law against the
// closed forms of SPEC §8a (Mueller–Poeschel Pade for e, Hertz for the elastic
// contact time and maximum overlap), and the e -> A_n inversion.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "contact/head_on_collision.hpp"
#include "contact/pair_params.hpp"
#include "contact/restitution_theory.hpp"
#include "core/constants.hpp"
#include "paper_species.hpp"

namespace shz {
namespace {

using test::kOmegaRs;
using test::kPaperA_n;
using test::species_A;
using test::species_B;

double mass(const Species& s) { return s.density * (kPi / 6.0) * s.diameter * s.diameter * s.diameter; }

// A pair of species at their mean diameters, as simulate_head_on_species sees it.
struct Pair {
  const char* name;
  Species a, b;
  double m_eff() const { return mass(a) * mass(b) / (mass(a) + mass(b)); }
  double R_star() const { return effective_radius(0.5 * a.diameter, 0.5 * b.diameter); }
  PairParams params(double A_n) const { return make_pair_params(a.material, b.material, A_n); }
  double rho() const { return hertz_rho(params(0).E_star, R_star()); }
};
const Pair kPairs[] = {{"A-A", species_A(), species_A()},
                       {"B-B", species_B(), species_B()},
                       {"A-B", species_A(), species_B()}};

// 0.0248 m/s = omega_o R_s, the speed at which the paper calibrates A_n.
const double kSpeeds[] = {0.01, kOmegaRs, 0.1, 0.5};

TEST(Restitution, PadeLimitsAndMonotone) {
  EXPECT_EQ(pade_restitution_vstar(0.0), 1.0);
  EXPECT_EQ(pade_restitution(0.0, 1e5, 1e-5, 0.1), 1.0);  // no dissipation
  // Falls monotonically to 0: A_n_for_restitution relies on it (bisection).
  double prev = 1.0;
  for (double s = 1e-3; s < 50.0; s += 1e-3) {
    const double e = pade_restitution_vstar(s);
    ASSERT_LT(e, prev) << "v* = " << s;
    ASSERT_GT(e, 0.0);
    prev = e;
  }
  EXPECT_LT(prev, 1e-4);
}

TEST(Restitution, PadeVersusHeadOnSimulation) {
  // The series of the Pade is exact to O(v*^4) and the [3/6] approximant stays
  // within 0.03 % of the integrated e up to v* = 1 (e = 0.39); at these speeds
  // v* < 0.26 and the two agree to ~1e-6, far inside the 1 % asked for.
  for (const Pair& p : kPairs)
    for (double v : kSpeeds) {
      const double e_theory = pade_restitution(kPaperA_n, p.rho(), p.m_eff(), v);
      const CollisionResult r = simulate_head_on_species(p.a, p.b, p.params(kPaperA_n), v);
      EXPECT_NEAR(r.e / e_theory, 1.0, 0.01) << p.name << " v = " << v;
      EXPECT_NEAR(r.e / e_theory, 1.0, 1e-4) << p.name << " v = " << v;  // what it actually does
      EXPECT_LT(r.e, 1.0);
    }
}

TEST(Restitution, StrongDissipationStillMatchesPade) {
  // e = 0.70 for B-B at omega_o R_s (v* ~ 0.54): the regime a restitution
  // target in the config would put the contact in.
  const Pair& p = kPairs[1];
  const double A_n = A_n_for_restitution(0.70, p.rho(), p.m_eff(), kOmegaRs);
  const CollisionResult r = simulate_head_on_species(p.a, p.b, p.params(A_n), kOmegaRs);
  EXPECT_NEAR(r.e, 0.70, 0.01 * 0.70);
}

TEST(Restitution, ElasticHertzImpact) {
  for (const Pair& p : kPairs)
    for (double v : kSpeeds) {
      const PairParams pp = p.params(0.0);
      const CollisionResult r = simulate_head_on_species(p.a, p.b, pp, v);
      const double tc = hertz_contact_time(p.m_eff(), pp.E_star, p.R_star(), v);
      const double xm = hertz_max_overlap(p.m_eff(), pp.E_star, p.R_star(), v);
      EXPECT_NEAR(r.e, 1.0, 1e-3) << p.name << " v = " << v;
      EXPECT_NEAR(r.contact_time / tc, 1.0, 0.01) << p.name << " v = " << v;
      EXPECT_NEAR(r.max_overlap / xm, 1.0, 0.01) << p.name << " v = " << v;
    }
}

TEST(Restitution, HertzClosedFormsByHand) {
  // B-B at 1 m/s: m_eff = 1017 (pi/6)(3e-3)^3 / 2 = 7.18875e-6 kg, R* = 0.75 mm,
  // E* = 5e6/1.68 Pa:
  //   xi_max = (15 m v^2 / (16 E* sqrt(R*)))^{2/5} = 9.26773e-5 m
  //   t_c = 2.8683 (m^2 / (R* E*^2 v))^{1/5}      = 2.72778e-4 s
  const double m = 1017 * kPi / 6 * 27e-9 / 2, E = 5e6 / 1.68, R = 0.75e-3;
  EXPECT_NEAR(hertz_max_overlap(m, E, R, 1.0), 9.26773e-5, 1e-9);
  EXPECT_NEAR(hertz_contact_time(m, E, R, 1.0), 2.72778e-4, 1e-9);
  // Scalings: xi_max ~ v^{4/5}, t_c ~ v^{-1/5}.
  EXPECT_NEAR(hertz_max_overlap(m, E, R, 32.0) / hertz_max_overlap(m, E, R, 1.0), 16.0, 1e-12);
  EXPECT_NEAR(hertz_contact_time(m, E, R, 32.0) / hertz_contact_time(m, E, R, 1.0), 0.5, 1e-12);
}

TEST(Restitution, ContactTimeAndStepsReported) {
  const Pair& p = kPairs[1];
  const PairParams pp = p.params(kPaperA_n);
  const double tc = hertz_contact_time(p.m_eff(), pp.E_star, p.R_star(), kOmegaRs);
  const CollisionResult r = simulate_head_on_species(p.a, p.b, pp, kOmegaRs);
  // Automatic dt = t_c / 2000, plus a couple of free-flight steps.
  EXPECT_GE(r.steps, 2000);
  EXPECT_LE(r.steps, 2100);
  // Dissipation delays the recovery: the contact lasts slightly longer.
  EXPECT_GT(r.contact_time, tc);
  EXPECT_LT(r.contact_time, 1.01 * tc);
  // Explicit dt is honoured.
  EXPECT_NEAR(static_cast<double>(simulate_head_on_species(p.a, p.b, pp, kOmegaRs, tc / 500).steps), 505, 5);
}

TEST(Restitution, InversionRoundTrip) {
  for (const Pair& p : kPairs)
    for (double v : kSpeeds)
      for (double e : {0.999, 0.96, 0.9, 0.7, 0.5, 0.1, 0.01}) {
        const double A_n = A_n_for_restitution(e, p.rho(), p.m_eff(), v);
        EXPECT_GT(A_n, 0.0);
        EXPECT_NEAR(pade_restitution(A_n, p.rho(), p.m_eff(), v), e, 1e-9) << p.name << " v = " << v;
      }
  EXPECT_EQ(A_n_for_restitution(1.0, kPairs[0].rho(), kPairs[0].m_eff(), 0.1), 0.0);
  EXPECT_THROW(A_n_for_restitution(0.0, 1e5, 1e-5, 0.1), std::invalid_argument);
  EXPECT_THROW(A_n_for_restitution(1.2, 1e5, 1e-5, 0.1), std::invalid_argument);
  EXPECT_THROW(A_n_for_restitution(0.5, 1e5, 1e-5, 0.0), std::invalid_argument);
}

// The note in SPEC §1: the paper's A_n = 4.1e-6 s does not give the e = 0.70 it
// claims at omega_o R_s; it gives 0.961 (B-B) and 0.992 (A-A).
TEST(Restitution, PaperDissipationParameter) {
  const Pair &aa = kPairs[0], &bb = kPairs[1];
  EXPECT_NEAR(pade_restitution(kPaperA_n, bb.rho(), bb.m_eff(), kOmegaRs), 0.961, 0.002);
  EXPECT_NEAR(pade_restitution(kPaperA_n, aa.rho(), aa.m_eff(), kOmegaRs), 0.992, 0.002);
  EXPECT_NEAR(A_n_for_restitution(0.70, bb.rho(), bb.m_eff(), kOmegaRs) / 3.9e-5, 1.0, 0.05);
}

TEST(Restitution, RayleighTime) {
  // B: R_min = 0.92 * 1.5 mm = 1.38 mm, G = 5e6/2.8 Pa, nu = 0.4:
  //   pi * 1.38e-3 * sqrt(1017 / 1.785714e6) / (0.1631*0.4 + 0.8766) = 1.098516e-4 s
  EXPECT_NEAR(rayleigh_time(species_B()), 1.098516e-4, 1e-9);
  // A is 100x softer (sqrt -> 10x slower) and 2.5/3 the size.
  EXPECT_NEAR(rayleigh_time(species_A()) / rayleigh_time(species_B()), 10.0 * 2.5 / 3.0, 1e-12);
}

}  // namespace
}  // namespace shz
