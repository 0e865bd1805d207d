// The engine's profile (engine/profile.hpp) on made-up clock readings: each
// phase gets the interval its definition names, rebuild steps stay out of
// the prefetch's trial, and a fixed prefetch_from decides by the particle
// count alone. (The trial itself: test_prefetch_tuner.cpp.)
#include <gtest/gtest.h>

#include "engine/profile.hpp"

namespace shz {
namespace {

TEST(EngineProfile, PhasesAreTheIntervalsBetweenTheClocks) {
  EngineProfile prof;  // tuned (prefetch_from -1)
  // A step with a rebuild: drift 1 s, rebuild 2 s, pairs 4 s, particles 8 s.
  prof.clock = {100, 101, 101, 103, 107};
  prof.step_done(115, true);
  // A step without: drift 0.5 s, pairs 0.25 s, particles 0.125 s.
  prof.clock = {200, 200.5, 0, 0, 200.75};
  prof.step_done(200.875, false);
  const PhaseTimes& ph = prof.phases();
  EXPECT_EQ(ph.steps, 2);
  EXPECT_EQ(ph.drift, 1.5);
  EXPECT_EQ(ph.neighbour, 2.0);
  EXPECT_EQ(ph.pairs, 4.25);
  EXPECT_EQ(ph.particles, 8.125);
  EXPECT_EQ(ph.total(), 15.875);
  prof.reset_phases();
  EXPECT_EQ(prof.phases().steps, 0);
}

TEST(EngineProfile, OnlyStepsWithoutARebuildFeedTheTrial) {
  EngineProfile prof;
  ASSERT_TRUE(prof.tunes());
  for (int k = 0; k < PrefetchTuner::kTrialCalls; ++k) {
    // Every pair loop with the prefetch 2^-10 s, without 2^-9 s (sums of
    // them are exact); rebuild steps in between claim the opposite and must
    // not count.
    const bool on = prof.prefetch(1000);
    prof.clock = {0, 0, 0, 0, on ? 0x1p-10 : 0x1p-9};
    prof.step_done(3e-3, false);
    prof.clock = {0, 0, 0, 0, on ? 9e-3 : 1e-4};
    prof.step_done(1e-2, true);
  }
  EXPECT_TRUE(prof.tuner().tuned());
  EXPECT_TRUE(prof.prefetch(1000));
  EXPECT_EQ(prof.tuner().mean_seconds(true), 0x1p-10);
  EXPECT_EQ(prof.tuner().mean_seconds(false), 0x1p-9);
  // A restore begins a new trial, whose first block runs without.
  prof.restart_trial();
  EXPECT_FALSE(prof.tuner().tuned());
  EXPECT_FALSE(prof.prefetch(1000));
  // Adopting a finished trial takes its decision.
  EngineProfile other;
  other.adopt_trial(PrefetchTuner{});
  EXPECT_FALSE(other.tuner().tuned());
}

TEST(EngineProfile, AFixedThresholdDecidesByTheParticleCount) {
  EngineProfile from_500(500);
  EXPECT_FALSE(from_500.tunes());
  EXPECT_FALSE(from_500.prefetch(499));
  EXPECT_TRUE(from_500.prefetch(500));
  // Never timed: the tuner sees nothing.
  from_500.clock = {0, 0, 0, 0, 1.0};
  from_500.step_done(2.0, false);
  EXPECT_EQ(from_500.tuner().mean_seconds(true) + from_500.tuner().mean_seconds(false), 0.0);
  EXPECT_TRUE(EngineProfile(0).prefetch(0));  // 0: always
}

}  // namespace
}  // namespace shz
