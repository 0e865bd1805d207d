// The prefetch's timing trial (engine/prefetch_tuner.hpp) on made-up times:
// after an untimed block it alternates blocks with and without the
// prefetch (on, off, off, on, ...), keeps the faster way by the summed
// times, reports the means it measured, and times both ways again after
// kRetuneAfter loops or a restart. (That the prefetch changes no bit is
// PairKernel.PrefetchChangesNoBit.)
#include <gtest/gtest.h>

#include "engine/prefetch_tuner.hpp"

namespace shz {
namespace {

constexpr int kTrial = PrefetchTuner::kTrialCalls;
constexpr int kBlock = PrefetchTuner::kBlock;

// Feeds a whole trial: every call with the prefetch takes `on`, without `off`.
void feed_trial(PrefetchTuner& t, double on, double off) {
  for (int c = 0; c < kTrial; ++c) {
    ASSERT_FALSE(t.tuned()) << c;
    t.record(t.current() ? on : off);
  }
}

TEST(PrefetchTuner, AlternatesBlocksDuringATrial) {
  PrefetchTuner t;
  // Blocks of kBlock calls: untimed (off), then on, off, off, on, on, off, off, on.
  const bool expected[] = {false, true, false, false, true, true, false, false, true};
  static_assert(sizeof expected / sizeof expected[0] == PrefetchTuner::kBlocks + 1);
  for (int c = 0; c < kTrial; ++c) {
    EXPECT_EQ(t.current(), expected[c / kBlock]) << c;
    t.record(1e-3);
  }
  EXPECT_TRUE(t.tuned());
}

// The untimed block does not count: however slow (cold caches), the
// decision and the means come from the timed blocks alone.
TEST(PrefetchTuner, TheFirstBlockIsNotTimed) {
  PrefetchTuner t;
  for (int c = 0; c < kTrial; ++c) {
    const double s = c < kBlock ? 1.0 : (t.current() ? 0.8e-3 : 1.0e-3);
    t.record(s);
  }
  EXPECT_TRUE(t.current());
  EXPECT_NEAR(t.mean_seconds(true), 0.8e-3, 1e-15);  // a sum of equal times over their count, to rounding
  EXPECT_NEAR(t.mean_seconds(false), 1.0e-3, 1e-15);  // a sum of equal times over their count, to rounding
}

TEST(PrefetchTuner, KeepsTheFasterWay) {
  PrefetchTuner t;
  feed_trial(t, 0.8e-3, 1.0e-3);
  ASSERT_TRUE(t.tuned());
  EXPECT_TRUE(t.current());
  // The means of the trial, each over its half of the calls.
  EXPECT_NEAR(t.mean_seconds(true), 0.8e-3, 1e-15);  // a sum of equal times over their count, to rounding
  EXPECT_NEAR(t.mean_seconds(false), 1.0e-3, 1e-15);  // a sum of equal times over their count, to rounding
  // Later times change nothing until the next trial, kRetuneAfter loops on.
  for (long c = 0; c + 1 < PrefetchTuner::kRetuneAfter; ++c) t.record(5.0);
  EXPECT_TRUE(t.tuned());
  EXPECT_TRUE(t.current());
  EXPECT_NEAR(t.mean_seconds(true), 0.8e-3, 1e-15);
  t.record(5.0);
  EXPECT_FALSE(t.tuned());  // a new trial
  feed_trial(t, 1.2e-3, 1.0e-3);
  EXPECT_FALSE(t.current());

  t.restart();
  EXPECT_FALSE(t.tuned());
  feed_trial(t, 1.0e-3, 0.9e-3);
  EXPECT_FALSE(t.current());
  EXPECT_NEAR(t.mean_seconds(false), 0.9e-3, 1e-15);  // a sum of equal times over their count, to rounding
}

// The sums decide, not single calls: one slow call (a VM's hiccup) in a
// block with the prefetch does not outweigh a consistent gain.
TEST(PrefetchTuner, OneOutlierDoesNotDecide) {
  PrefetchTuner t;
  bool spiked = false;
  for (int c = 0; c < kTrial; ++c) {
    double s = t.current() ? 0.9e-3 : 1.0e-3;
    if (t.current() && !spiked) {
      s = 2.0e-3;  // one call 2.2x slow: the "on" sum grows by 1.1e-3, less than its 3.2e-3 gain (32 calls)
      spiked = true;
    }
    t.record(s);
  }
  EXPECT_TRUE(t.current());
}

TEST(PrefetchTuner, NoTimesNoMeans) {
  const PrefetchTuner t;
  EXPECT_FALSE(t.tuned());
  EXPECT_FALSE(t.current());  // the untimed block runs without the prefetch
  EXPECT_EQ(t.mean_seconds(true), 0.0);
  EXPECT_EQ(t.mean_seconds(false), 0.0);
}

}  // namespace
}  // namespace shz
