// Mixing rules of SPEC §1 against values worked out by hand for the paper's
// materials (E_A = 50 kPa, E_B = 5000 kPa, nu = 0.4, mu_A = 0.005, mu_B = 0.2).
#include <gtest/gtest.h>

#include "contact/pair_params.hpp"
#include "paper_species.hpp"

namespace shz {
namespace {

using test::kPaperA_n;
using test::species_A;
using test::species_B;

constexpr double kRel = 1e-12;

// Same material: E* = E / (2 (1 - nu^2)) = E / 1.68; G = E / 2.8 and
// G* = G / (2 (2 - nu)) = E / 8.96; mu* = mu; A_t = 2 A_n E*.
TEST(PairParams, SoftSoft) {
  const PairParams p = make_pair_params(species_A().material, species_A().material, kPaperA_n);
  EXPECT_NEAR(p.E_star, 50e3 / 1.68, kRel * p.E_star);  // 29761.904762 Pa
  EXPECT_NEAR(p.G_star, 50e3 / 8.96, kRel * p.G_star);  // 5580.357143 Pa
  EXPECT_NEAR(p.mu, 0.005, 1e-15);
  EXPECT_DOUBLE_EQ(p.A_n, 4.1e-6);
  EXPECT_NEAR(p.A_t, 2 * 4.1e-6 * 50e3 / 1.68, kRel * p.A_t);  // 0.244048 Pa s
}

TEST(PairParams, HardHard) {
  const PairParams p = make_pair_params(species_B().material, species_B().material, kPaperA_n);
  EXPECT_NEAR(p.E_star, 5e6 / 1.68, kRel * p.E_star);  // 2976190.476 Pa
  EXPECT_NEAR(p.G_star, 5e6 / 8.96, kRel * p.G_star);  // 558035.714 Pa
  EXPECT_NEAR(p.mu, 0.2, 1e-15);
  EXPECT_NEAR(p.A_t, 2 * 4.1e-6 * 5e6 / 1.68, kRel * p.A_t);  // 24.404762 Pa s
}

// Unlike materials, same nu:
//   E* = E_A E_B / (0.84 (E_A + E_B)) = 2.5e11 / (0.84 * 5.05e6)  = 58934.4649 Pa
//   G* = E_A E_B / (2.8 * 1.6 (E_A + E_B)) = 2.5e11 / (4.48 * 5.05e6) = 11050.2122 Pa
//   mu* = 2 mu_A mu_B / (mu_A + mu_B) = 0.002 / 0.205 = 0.00975610 (close to mu_A)
//   A_t = 2 * 4.1e-6 * 58934.4649 = 0.483263 Pa s
TEST(PairParams, SoftHard) {
  const PairParams p = make_pair_params(species_A().material, species_B().material, kPaperA_n);
  EXPECT_NEAR(p.E_star, 2.5e11 / (0.84 * 5.05e6), kRel * p.E_star);
  EXPECT_NEAR(p.E_star, 58934.4649, 1e-4);
  EXPECT_NEAR(p.G_star, 2.5e11 / (4.48 * 5.05e6), kRel * p.G_star);
  EXPECT_NEAR(p.G_star, 11050.2122, 1e-4);
  EXPECT_NEAR(p.mu, 0.002 / 0.205, 1e-15);
  EXPECT_NEAR(p.A_t, 2 * 4.1e-6 * 58934.4649, 1e-7);
}

TEST(PairParams, MixingIsSymmetric) {
  const PairParams ab = make_pair_params(species_A().material, species_B().material, kPaperA_n);
  const PairParams ba = make_pair_params(species_B().material, species_A().material, kPaperA_n);
  EXPECT_DOUBLE_EQ(ab.E_star, ba.E_star);
  EXPECT_DOUBLE_EQ(ab.G_star, ba.G_star);
  EXPECT_DOUBLE_EQ(ab.mu, ba.mu);
  EXPECT_DOUBLE_EQ(ab.A_t, ba.A_t);
}

// A frictionless partner makes the pair frictionless (harmonic mean -> 0).
TEST(PairParams, ZeroFrictionDominates) {
  EXPECT_EQ(mixed_friction(0.0, 0.2), 0.0);
  EXPECT_EQ(mixed_friction(0.2, 0.0), 0.0);
}

// R* = R_i R_j / (R_i + R_j): 1.25 mm and 1.5 mm give 1.875/2.75 mm = 0.681818 mm.
TEST(PairParams, EffectiveRadius) {
  EXPECT_NEAR(effective_radius(1.25e-3, 1.5e-3), 1.25e-3 * 1.5e-3 / 2.75e-3, 1e-18);
  EXPECT_NEAR(effective_radius(1.5e-3, 1.5e-3), 0.75e-3, 1e-18);
}

}  // namespace
}  // namespace shz
