// Segregation statistics and the sampling schedule.
#include <gtest/gtest.h>

#include "analysis/sample_schedule.hpp"
#include "analysis/segregation.hpp"
#include "synthetic.hpp"

namespace shz {
namespace {

// Species A at r = 10, 30 mm (z = 1, 3 mm), species B at r = 50 mm (z = 5 mm),
// plus a glued A particle that must not count.
TEST(Segregation, MeansAndHistogramsOfMobileParticles) {
  ParticleSample p;
  test::push_particle(p, test::cyl(0.010, 0.3, 0.001), {}, 1e-3, 1e-6, 0);
  test::push_particle(p, test::cyl(0.030, 2.0, 0.003), {}, 1e-3, 1e-6, 0);
  test::push_particle(p, test::cyl(0.050, 4.0, 0.005), {}, 1e-3, 1e-6, 1);
  test::push_particle(p, test::cyl(0.070, 1.0, 0.0012), {}, 1e-3, 1e-6, 0);
  p.fixed.back() = 1;
  const auto m = species_means(p);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].count, 2);
  EXPECT_NEAR(m[0].mean_r, 0.020, 1e-15);
  EXPECT_NEAR(m[0].mean_z, 0.002, 1e-15);
  EXPECT_EQ(m[1].count, 1);
  EXPECT_NEAR(m[1].mean_r, 0.050, 1e-15);

  SegregationBins bins;
  bins.r_max = 0.075; bins.n_r = 3; bins.z_max = 0.006; bins.n_z = 3;
  const Segregation s = segregation(p, bins);
  EXPECT_EQ(s.p_r[0], (std::vector<double>{0.5, 0.5, 0.0}));
  EXPECT_EQ(s.p_r[1], (std::vector<double>{0.0, 0.0, 1.0}));
  EXPECT_EQ(s.p_z[0], (std::vector<double>{0.5, 0.5, 0.0}));
  EXPECT_EQ(s.p_z[1], (std::vector<double>{0.0, 0.0, 1.0}));
  const std::string csv = segregation_csv(s);
  EXPECT_EQ(csv.rfind("axis,lo[m],hi[m],center[m],p_A,p_B\nr,0,0.025,0.0125,0.5,0\n", 0), 0u);
  EXPECT_NE(csv.find("\nz,0.004,0.006,0.005,0,1\n"), std::string::npos);
}

TEST(Segregation, EmptySpeciesHasNaNMeans) {
  ParticleSample p;
  test::push_particle(p, test::cyl(0.010, 0.3, 0.001), {}, 1e-3, 1e-6, 0);
  const auto m = species_means(p);
  EXPECT_EQ(m[1].count, 0);
  EXPECT_TRUE(std::isnan(m[1].mean_r));
}

// 600 samples over lambda 80..100, stepping in lambda much finer than the
// sample spacing: exactly 600 taken, the first at 80 + 20/1200, evenly spread.
TEST(SampleSchedule, EvenlySpreadOverWindow) {
  AnalysisParams p;
  long taken = 0;
  double first = -1, last = -1;
  for (long k = 0; k <= 1100000; ++k) {
    const double lambda = k * 1e-4;
    if (sample_due(p, taken, lambda)) {
      if (taken == 0) first = lambda;
      last = lambda;
      ++taken;
    }
  }
  EXPECT_EQ(taken, 600);
  EXPECT_NEAR(first, 80 + 20.0 / 1200, 1e-4);
  EXPECT_NEAR(last, 100 - 20.0 / 1200, 1e-4);
  EXPECT_FALSE(sample_due(p, 600, 99.99));
}

}  // namespace
}  // namespace shz
