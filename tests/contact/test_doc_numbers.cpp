// The numbers quoted in docs/contact.md, recomputed and checked to the digits
// shown there, and printed as the tables of that page:
//   ./build-contact/test_contact --gtest_filter='DocNumbers.*'
// If one of these fails, the code changed and the page must be updated.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "contact/head_on_collision.hpp"
#include "contact/pair_params.hpp"
#include "contact/restitution_theory.hpp"
#include "core/constants.hpp"
#include "paper_species.hpp"

namespace shz {
namespace {

using test::kOmegaRs;
using test::kPaperA_n;

double mass(const Species& s) { return s.density * (kPi / 6.0) * s.diameter * s.diameter * s.diameter; }

struct PairNumbers {
  double m_eff, R_star, rho, v_star, e_pade, e_sim, A_n_070, e_sim_070;
};

PairNumbers pair_numbers(const Species& a, const Species& b) {
  PairNumbers p{};
  const PairParams pp = make_pair_params(a.material, b.material, kPaperA_n);
  p.m_eff = mass(a) * mass(b) / (mass(a) + mass(b));
  p.R_star = effective_radius(0.5 * a.diameter, 0.5 * b.diameter);
  p.rho = hertz_rho(pp.E_star, p.R_star);
  p.v_star = std::sqrt(1.5 * kPaperA_n * std::pow(p.rho / p.m_eff, 0.4)) * std::pow(kOmegaRs, 0.1);
  p.e_pade = pade_restitution(kPaperA_n, p.rho, p.m_eff, kOmegaRs);
  p.e_sim = simulate_head_on_species(a, b, pp, kOmegaRs).e;
  p.A_n_070 = A_n_for_restitution(0.70, p.rho, p.m_eff, kOmegaRs);
  p.e_sim_070 = simulate_head_on_species(a, b, make_pair_params(a.material, b.material, p.A_n_070), kOmegaRs).e;
  return p;
}

TEST(DocNumbers, TimeStep) {
  const Species A = test::species_A(), B = test::species_B();
  const double tA = rayleigh_time(A), tB = rayleigh_time(B);
  const double dt = 0.15 * std::min(tA, tB);  // RunParams::dt_fraction default
  std::printf("Rayleigh time A %.4e s, B %.4e s; dt = 0.15 x %.4e = %.4e s\n", tA, tB, tB, dt);
  EXPECT_NEAR(tA, 9.154e-4, 1e-7);
  EXPECT_NEAR(tB, 1.0985e-4, 1e-8);
  EXPECT_NEAR(dt, 1.648e-5, 1e-8);
  std::printf("| pair | v [m/s] | Hertz t_c [s] | steps per t_c | xi_max [m] | xi_max / d | e Pade | e at engine dt |\n");
  const struct { const char* name; Species a, b; } pairs[] = {{"A-A", A, A}, {"B-B", B, B}, {"A-B", A, B}};
  for (const auto& p : pairs)
    for (double v : {kOmegaRs, 1.0}) {
      const PairParams pp = make_pair_params(p.a.material, p.b.material, kPaperA_n);
      const double m = mass(p.a) * mass(p.b) / (mass(p.a) + mass(p.b));
      const double R = effective_radius(0.5 * p.a.diameter, 0.5 * p.b.diameter);
      const double tc = hertz_contact_time(m, pp.E_star, R, v);
      const double xm = hertz_max_overlap(m, pp.E_star, R, v);
      const double ep = pade_restitution(kPaperA_n, hertz_rho(pp.E_star, R), m, v);
      const double es = simulate_head_on_species(p.a, p.b, pp, v, dt).e;
      std::printf("| %s | %.4f | %.3e | %.1f | %.3e | %.4f | %.4f | %.4f |\n", p.name, v, tc, tc / dt, xm,
                  xm / std::min(p.a.diameter, p.b.diameter), ep, es);
      // The engine's step resolves every collision well enough for e.
      EXPECT_GT(tc / dt, 15.0);
      EXPECT_NEAR(es / ep, 1.0, 1e-4);
    }
  const PairParams bb = make_pair_params(B.material, B.material, kPaperA_n);
  const double m = mass(B) / 2, R = 0.75e-3;
  EXPECT_NEAR(hertz_contact_time(m, bb.E_star, R, kOmegaRs), 5.716e-4, 1e-7);
  EXPECT_NEAR(hertz_contact_time(m, bb.E_star, R, 1.0), 2.728e-4, 1e-7);
  EXPECT_NEAR(hertz_contact_time(m, bb.E_star, R, kOmegaRs) / dt, 34.7, 0.05);
  EXPECT_NEAR(hertz_contact_time(m, bb.E_star, R, 1.0) / dt, 16.6, 0.05);
}

TEST(DocNumbers, RestitutionAtOmegaRs) {
  const Species A = test::species_A(), B = test::species_B();
  const PairNumbers aa = pair_numbers(A, A), bb = pair_numbers(B, B), ab = pair_numbers(A, B);
  std::printf("| pair | m_eff [kg] | R* [m] | v* | e Pade | e simulated | A_n for e = 0.70 [s] | e simulated with it |\n");
  for (auto [name, p] : {std::pair{"A-A", aa}, std::pair{"B-B", bb}, std::pair{"A-B", ab}})
    std::printf("| %s | %.4e | %.4e | %.4f | %.4f | %.4f | %.3e | %.4f |\n", name, p.m_eff, p.R_star, p.v_star,
                p.e_pade, p.e_sim, p.A_n_070, p.e_sim_070);
  EXPECT_NEAR(aa.e_pade, 0.9924, 5e-5);
  EXPECT_NEAR(bb.e_pade, 0.9611, 5e-5);
  EXPECT_NEAR(ab.e_pade, 0.9908, 5e-5);
  EXPECT_NEAR(aa.e_sim, 0.9924, 5e-5);
  EXPECT_NEAR(bb.e_sim, 0.9611, 5e-5);
  EXPECT_NEAR(ab.e_sim, 0.9908, 5e-5);
  EXPECT_NEAR(aa.A_n_070, 2.060e-4, 5e-8);
  EXPECT_NEAR(bb.A_n_070, 3.918e-5, 5e-9);
  EXPECT_NEAR(ab.A_n_070, 1.693e-4, 5e-8);
  for (const PairNumbers& p : {aa, bb, ab}) EXPECT_NEAR(p.e_sim_070, 0.7000, 5e-5);
}

}  // namespace
}  // namespace shz
