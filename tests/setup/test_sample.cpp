// Sample composition: Table 1 vs the volume-substitution rule, material cases.
#include <gtest/gtest.h>

#include <cmath>

#include "paper_sample.hpp"
#include "setup/sample.hpp"

namespace shz {
namespace {

TEST(SampleCounts, Table1ValuesUsedExactlyForPaperX) {
  const auto sp = test::paper_species();
  for (int k = 0; k < 7; ++k) {
    SampleParams p;
    p.X = kTable1X[k];
    const SampleCounts c = sample_counts(p, sp, 1.0);
    EXPECT_EQ(c.A, kTable1A[k]);
    EXPECT_EQ(c.B, kTable1B[k]);
  }
}

TEST(SampleCounts, VolumeRuleReproducesTable1WithinFewPercent) {
  // SPEC §4: the rule (N0 - N_A) d_A^3 = N_B d_B^3 reproduces Table 1 "to
  // within a few percent". Measured worst case here: N_A at X = 0.85 (~4 %
  // of the table value, which is itself small); we assert 5 % per count
  // relative to the total N0 = 26975 (a fair scale for small counts) and 2 %
  // for the larger count.
  const auto sp = test::paper_species();
  for (int k = 1; k < 6; ++k) {
    double NA, NB;
    volume_rule_counts(kTable1X[k], kTable1A[0], sp[0].diameter, sp[1].diameter, NA, NB);
    EXPECT_NEAR(NA, kTable1A[k], 0.05 * kTable1A[0]) << "X = " << kTable1X[k];
    EXPECT_NEAR(NB, kTable1B[k], 0.05 * kTable1A[0]) << "X = " << kTable1X[k];
    EXPECT_NEAR(NB / (NA + NB), kTable1X[k], 1e-12);  // the rule keeps X exact
    const double big = std::max(kTable1A[k], kTable1B[k]);
    EXPECT_NEAR(std::max(NA, NB), big, 0.02 * big) << "X = " << kTable1X[k];
  }
  // Same solid volume as the pure-A sample (the rule's definition).
  double NA, NB;
  volume_rule_counts(0.3, 26975, 2.5e-3, 3e-3, NA, NB);
  EXPECT_NEAR(NA * std::pow(2.5e-3, 3) + NB * std::pow(3e-3, 3), 26975 * std::pow(2.5e-3, 3), 1e-9 * 26975 * std::pow(2.5e-3, 3));
}

TEST(SampleCounts, ScaledByAreaAndOverridable) {
  const auto sp = test::paper_species();
  SampleParams p;
  p.X = 0.5;
  const SampleCounts q = sample_counts(p, sp, 1.0 / 12);
  EXPECT_EQ(q.A, std::lround(9757.0 / 12));
  EXPECT_EQ(q.B, std::lround(9917.0 / 12));
  p.count_A = 10;
  p.count_B = 20;
  const SampleCounts o = sample_counts(p, sp, 1.0 / 12);
  EXPECT_EQ(o.A, 10);
  EXPECT_EQ(o.B, 20);
}

TEST(MaterialCases, Table3) {
  const auto sp = test::paper_species();
  auto s = apply_material_case(sp, MaterialCase::ESoftMuReal);
  EXPECT_EQ(s[1].material.youngs_modulus, 50e3);
  EXPECT_EQ(s[1].material.friction, 0.20);
  s = apply_material_case(sp, MaterialCase::EHardMuReal);
  EXPECT_EQ(s[0].material.youngs_modulus, 5000e3);
  EXPECT_EQ(s[0].material.friction, 0.005);
  s = apply_material_case(sp, MaterialCase::ERealMuSoft);
  EXPECT_EQ(s[1].material.friction, 0.005);
  EXPECT_EQ(s[1].material.youngs_modulus, 5000e3);
  s = apply_material_case(sp, MaterialCase::ERealMuHard);
  EXPECT_EQ(s[0].material.friction, 0.20);
  EXPECT_EQ(s[0].material.youngs_modulus, 50e3);
  s = apply_material_case(sp, MaterialCase::Real);
  EXPECT_EQ(s[0].material.youngs_modulus, 50e3);
  EXPECT_EQ(s[1].material.youngs_modulus, 5000e3);
}

}  // namespace
}  // namespace shz
