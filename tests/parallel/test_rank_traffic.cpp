// The ranks' traffic summary on one rank (no messages): per-step averages
// over the steps between two counter snapshots. The MPI means and maxima
// over real ranks are checked by parallel.mpi_bench (docs/mpi.md).
#include <gtest/gtest.h>

#include "parallel/rank_traffic.hpp"

namespace shz {
namespace {

using parallel::TrafficCounters;
using parallel::TrafficSummary;

TEST(RankTraffic, SinceCountsOnlyTheStepsBetweenTwoSnapshots) {
  const TrafficCounters before{1000, 300, 50, 10, 7};
  const TrafficCounters after{5000, 700, 250, 30, 9};
  const TrafficCounters d = after.since(before);
  EXPECT_EQ(d.halo, 4000);
  EXPECT_EQ(d.rebuilds, 400);
  EXPECT_EQ(d.gathers, 200);
  EXPECT_EQ(d.steps, 20);
  EXPECT_EQ(d.ghosts, 9);  // a level, not a count: the ghosts held now
}

TEST(RankTraffic, OneRankSummaryIsThePerStepAverage) {
  // 20 steps: 4000 / 20 = 200 B per step of ghost exchange, and so on.
  const TrafficSummary s = TrafficSummary::over_ranks(TrafficCounters{4000, 400, 200, 20, 9});
  EXPECT_EQ(s.ranks, 1);
  EXPECT_DOUBLE_EQ(s.halo.mean, 200.0);
  EXPECT_DOUBLE_EQ(s.halo.max, 200.0);
  EXPECT_DOUBLE_EQ(s.rebuilds.mean, 20.0);
  EXPECT_DOUBLE_EQ(s.gathers.max, 10.0);
  EXPECT_DOUBLE_EQ(s.ghosts.mean, 9.0);
  EXPECT_NE(s.describe().find("ghost exchange 200 / 200"), std::string::npos) << s.describe();
}

TEST(RankTraffic, NoStepsGiveNoDivisionByZero) {
  const TrafficSummary s = TrafficSummary::over_ranks(TrafficCounters{});
  EXPECT_DOUBLE_EQ(s.halo.mean, 0.0);
  EXPECT_DOUBLE_EQ(s.rebuilds.max, 0.0);
}

}  // namespace
}  // namespace shz
