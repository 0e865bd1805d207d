// WindowSeries (analysis/window_series.hpp): the blocks take exactly the main
// window's samples, each window is summarised from its own samples only, and
// a series restored from its bundle mid-window continues bit for bit.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/sample_schedule.hpp"
#include "analysis/window_series.hpp"
#include "core/constants.hpp"
#include "synthetic.hpp"

namespace shz {
namespace {

constexpr double kAlpha = kPi / 6, kOmega = 0.52, kH = 0.02;

// An erf flow with its centre at Rc, on a fine lattice (no sampling noise).
Snapshot erf_flow(double Rc, double W, double lambda) {
  Snapshot s;
  s.lambda = lambda;
  s.particles = test::ring_lattice(0.0, 0.075, 0.0, kH, 5e-4, kAlpha, 600, [&](const Vec3& x) {
    const double r = std::hypot(x.x, x.y);
    return cross(Vec3{0, 0, kOmega * (0.5 - 0.5 * std::erf((r - Rc) / W))}, x);
  });
  return s;
}

AnalysisParams params() {
  AnalysisParams a;
  a.width = 1.25e-3;
  a.lambda_window_begin = 1.0;
  a.lambda_window_end = 2.0;
  a.samples = 10;
  a.z_top = 0.016;
  return a;
}
const CgGrid kGrid{0.0, 0.075, 0.0, 0.03, 1e-3, kAlpha};
const BandGeometry kGeom{kOmega, kH, 0.0476, 0.075};

TEST(WindowSeries, BlocksTakeTheMainWindowsSamplesExactly) {
  const AnalysisParams a = params();
  WindowSeries blocks({a.lambda_window_begin, a.lambda_window_end - a.lambda_window_begin, a.samples, 2, 5}, a,
                      kGrid, kGeom, false);
  for (long k = 0; k < a.samples; ++k) {
    ASSERT_EQ(blocks.next_lambda(), sample_lambda(a, k)) << "sample " << k;  // bit for bit
    blocks.accumulate(erf_flow(0.045, 0.006, sample_lambda(a, k)));
  }
  EXPECT_TRUE(blocks.done());
  EXPECT_EQ(blocks.windows().size(), 5u);
  EXPECT_TRUE(std::isinf(blocks.next_lambda()));
  EXPECT_DOUBLE_EQ(blocks.windows()[4].lambda_begin, 1.8);
  EXPECT_DOUBLE_EQ(blocks.windows()[4].lambda_end, 2.0);
}

// Window j sees a band centred at 40 + 3 j mm; each summary must find its own
// centre (less the kernel's r^2-weighting shift 3 s^2 / R_c, docs/analysis.md
// §4), not a mixture, and the species means of its own samples.
TEST(WindowSeries, EachWindowIsSummarisedFromItsOwnSamples) {
  const AnalysisParams a = params();
  WindowSeries evo({0.0, 0.5, 2, 2, -1}, a, kGrid, kGeom, true);
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 2; ++i) {
      ASSERT_TRUE(evo.due(evo.next_lambda()));
      const bool completes = evo.accumulate(erf_flow(0.040 + 0.003 * j, 0.006, evo.next_lambda()));
      EXPECT_EQ(completes, i == 1);
    }
  ASSERT_EQ(evo.windows().size(), 3u);
  EXPECT_FALSE(evo.done());  // unbounded: the run's end stops it
  for (int j = 0; j < 3; ++j) {
    const WindowSummary& w = evo.windows()[static_cast<std::size_t>(j)];
    const double Rc = 0.040 + 0.003 * j, sd = 0.974 * 1.25e-3;
    ASSERT_TRUE(w.band.top.valid) << "window " << j;
    EXPECT_NEAR(w.band.top.R_c, Rc - 3 * sd * sd / Rc, 0.03e-3) << "window " << j;
    EXPECT_NEAR(w.band.top.W, std::sqrt(0.006 * 0.006 + 2 * sd * sd), 0.01 * 0.006);
    EXPECT_EQ(w.samples, 2);
    EXPECT_DOUBLE_EQ(w.lambda_begin, 0.5 * j);
    EXPECT_FALSE(w.band.rows.empty());
    // The lattice alternates species; both are spread over the same rows,
    // so their mean heights agree to a lattice step.
    EXPECT_NEAR(w.mean_z[0], w.mean_z[1], 5e-4);
    EXPECT_NEAR(w.mean_z[0], kH / 2, 5e-4);
  }
}

TEST(WindowSeries, RestoredMidWindowContinuesBitForBit) {
  const AnalysisParams a = params();
  const WindowPlan plan{0.0, 1.0, 3, 3, -1};
  WindowSeries whole(plan, a, kGrid, kGeom, true);
  WindowSeries first(plan, a, kGrid, kGeom, true);
  std::vector<Snapshot> snaps;
  for (int k = 0; k < 6; ++k) snaps.push_back(erf_flow(0.042 + 0.001 * k, 0.005 + 0.0005 * k, whole.next_lambda()));
  for (const Snapshot& s : snaps) whole.accumulate(s);
  for (int k = 0; k < 4; ++k) first.accumulate(snaps[static_cast<std::size_t>(k)]);
  WindowSeries resumed = WindowSeries::from_bundle(first.to_bundle());
  EXPECT_EQ(resumed.next_lambda(), first.next_lambda());
  for (int k = 4; k < 6; ++k) resumed.accumulate(snaps[static_cast<std::size_t>(k)]);
  EXPECT_EQ(window_rows_csv(resumed.windows()), window_rows_csv(whole.windows()));
  EXPECT_EQ(window_profiles_csv(resumed.windows()), window_profiles_csv(whole.windows()));
  ASSERT_EQ(resumed.windows().size(), 2u);
}

TEST(HeadlineHeight, FixedUnlessTheBedIsTooShallow) {
  const double s = 1.2e-3;
  EXPECT_EQ(headline_height(0.016, 0.020, s).z, 0.016);
  EXPECT_FALSE(headline_height(0.016, 0.020, s).fallback);
  const HeadlineHeight shallow = headline_height(0.016, 0.017, s);  // 16 mm > H - s = 15.8 mm
  EXPECT_TRUE(shallow.fallback);
  EXPECT_DOUBLE_EQ(shallow.z, 0.8 * 0.017);
  const HeadlineHeight automatic = headline_height(-1, 0.021, s);
  EXPECT_FALSE(automatic.fallback);
  EXPECT_DOUBLE_EQ(automatic.z, 0.8 * 0.021);
}

}  // namespace
}  // namespace shz
