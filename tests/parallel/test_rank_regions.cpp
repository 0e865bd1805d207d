// The ranks' regions (parallel/rank_regions.hpp) as pure functions of
// positions: balance by count, the same bits from the same positions in any
// order, the layout's choice and refusal, and a ghost rule that never misses
// a region within reach (checked against brute-force distances).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>

#include "../engine/engine_fixtures.hpp"
#include "core/rng.hpp"
#include "parallel/rank_regions.hpp"

namespace shz {
namespace {

using parallel::RankRegions;

using test::wedge_of;

// n points uniform in area over r in [r0, r1), angles [0, sector), z in [0, 20 mm).
std::vector<Vec3> cloud(int n, double r0, double r1, double sector, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Vec3> x;
  for (int i = 0; i < n; ++i) {
    const double r = std::sqrt(rng.uniform(r0 * r0, r1 * r1)), th = rng.uniform(0, sector);
    x.push_back({r * std::cos(th), r * std::sin(th), rng.uniform(0, 0.02)});
  }
  return x;
}

TEST(RankRegions, EqualSectorsSplitTheWedgeIntoEqualAngles) {
  const RankRegions s = RankRegions::sectors(wedge_of(90), 3);  // 30 degrees each
  auto at = [](double deg) { return Vec3{std::cos(deg * kPi / 180), std::sin(deg * kPi / 180), 0.0}; };
  EXPECT_EQ(s.owner(at(1)), 0);
  EXPECT_EQ(s.owner(at(29)), 0);
  EXPECT_EQ(s.owner(at(31)), 1);
  EXPECT_EQ(s.owner(at(61)), 2);
  EXPECT_EQ(s.owner(at(89.9)), 2);
  // Past a face (between two rebuilds): the other side's sector, as its wrap will put it.
  EXPECT_EQ(s.owner(at(-0.5)), 2);
  EXPECT_EQ(s.owner(at(90.5)), 0);
}

TEST(RankRegions, GhostRanksAreTheSectorsWithinReachAcrossFacesToo) {
  const RankRegions s = RankRegions::sectors(wedge_of(90), 3);
  std::vector<int> near;
  // r = 10 mm, 1 degree past the 30-degree cut: 0.17 mm from sector 0.
  const double r = 0.010;
  auto at = [&](double deg) { return Vec3{r * std::cos(deg * kPi / 180), r * std::sin(deg * kPi / 180), 0.0}; };
  s.near(at(31), 0.0005, 1, near);
  EXPECT_EQ(near, std::vector<int>{0});
  s.near(at(45), 0.0005, 1, near);  // 15 degrees (2.6 mm) from either cut
  EXPECT_TRUE(near.empty());
  s.near(at(0.5), 0.0005, 0, near);  // across the periodic face: the last sector
  EXPECT_EQ(near, std::vector<int>{2});
  s.near(at(0.5), 0.02, 0, near);  // reach past the axis: every other rank
  EXPECT_EQ(near, (std::vector<int>{1, 2}));
}

TEST(RankRegions, BandsAndSectorsOwnAboutTheSameCounts) {
  const std::vector<Vec3> x = cloud(3000, 0.0, 0.030, kPi / 2, 1);
  for (int ranks : {2, 3, 4, 5, 6, 8})
    for (int bands : {1, 2, 3}) {
      const RankRegions r = RankRegions::layout(wedge_of(90), ranks, bands, x);
      ASSERT_EQ(r.bands(), std::min(bands, ranks));
      const std::vector<long> c = r.counts(x);
      const auto [lo, hi] = std::minmax_element(c.begin(), c.end());
      // Quantile cuts: within a particle or two of each other (no ties here).
      EXPECT_LE(*hi - *lo, 2) << r.describe();
      EXPECT_LE(RankRegions::imbalance(c), parallel::kRebalanceAt) << r.describe();
    }
}

TEST(RankRegions, TheSamePositionsInAnyOrderGiveTheSameBits) {
  std::vector<Vec3> x = cloud(2000, 0.002, 0.030, kPi / 2, 2);
  const RankRegions a = RankRegions::layout(wedge_of(90), 6, 2, x);
  std::mt19937 g(3);
  std::shuffle(x.begin(), x.end(), g);
  const RankRegions b = RankRegions::layout(wedge_of(90), 6, 2, x);
  ASSERT_EQ(a.bands(), b.bands());
  ASSERT_EQ(a.edges().size(), 1u);
  EXPECT_EQ(std::memcmp(a.edges().data(), b.edges().data(), sizeof(double)), 0);
  for (int k = 0; k < a.bands(); ++k) {
    ASSERT_EQ(a.cuts(k).size(), b.cuts(k).size());
    EXPECT_EQ(std::memcmp(a.cuts(k).data(), b.cuts(k).data(), a.cuts(k).size() * sizeof(double)), 0);
  }
  EXPECT_TRUE(a == b);
  // rebalanced() keeps the layout and, on the same positions, the regions.
  EXPECT_TRUE(a.rebalanced(x) == a);
}

TEST(RankRegions, RebalancingFollowsTheParticlesAndKeepsTheLayout) {
  const std::vector<Vec3> x = cloud(2400, 0.0, 0.030, kPi / 2, 4);
  const RankRegions r = RankRegions::layout(wedge_of(90), 4, 2, x);
  // The particles crowd into the first 60 % of the wedge and inwards.
  std::vector<Vec3> y;
  for (const Vec3& v : x) {
    const double rho = std::hypot(v.x, v.y) * 0.8, th = r.angle(v) * 0.6;
    y.push_back({rho * std::cos(th), rho * std::sin(th), v.z});
  }
  EXPECT_GT(RankRegions::imbalance(r.counts(y)), 1.3);
  const RankRegions s = r.rebalanced(y);
  EXPECT_EQ(s.bands(), 2);
  EXPECT_EQ(s.sectors_in(0), 2);
  EXPECT_EQ(s.sectors_in(1), 2);
  EXPECT_LE(RankRegions::imbalance(s.counts(y)), 1.01);
}

TEST(RankRegions, PureSectorsWhenTheyFitElseBandsElseRefused) {
  // The tiny test cell's bed (tests/cli/tiny.toml): a 90-degree wedge of
  // 30 mm, particles of 2.7 mm; 3 diameters are 8.1 mm.
  const std::vector<Vec3> x = cloud(3000, 0.0015, 0.0285, kPi / 2, 5);
  const double d = 0.0027;
  const RankRegions three = RankRegions::balanced(wedge_of(90), 3, x, d);
  EXPECT_EQ(three.bands(), 1) << three.describe();
  const RankRegions four = RankRegions::balanced(wedge_of(90), 4, x, d);  // 22.5 degrees: 7.5 mm at 19 mm
  EXPECT_EQ(four.bands(), 2) << four.describe();
  EXPECT_GE(four.thinnest(x, d), 3 * d);
  EXPECT_LT(RankRegions::layout(wedge_of(90), 4, 1, x).thinnest(x, d), 3 * d);
  try {
    RankRegions::balanced(wedge_of(90), 12, x, d);
    FAIL() << "12 ranks accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("less than 3 particle diameters"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("use at most "), std::string::npos) << e.what();
  }
  // One rank, or no particles: nothing to refuse.
  EXPECT_EQ(RankRegions::balanced(wedge_of(90), 1, x, d).ranks(), 1);
  EXPECT_EQ(RankRegions::balanced(wedge_of(90), 8, {}, d).bands(), 1);
}

// Every point y within d of x (directly or through a periodic image) is
// owned by x's owner or by a rank near() returns.
void expect_near_never_misses(const RankRegions& r, const Wedge& wedge, const std::vector<Vec3>& pts, double d) {
  std::vector<int> near;
  long checked = 0, all = 0;
  for (const Vec3& x : pts) {
    const int self = r.owner(x);
    r.near(x, d, self, near);
    all += static_cast<long>(near.size()) == r.ranks() - 1;
    for (const Vec3& y : pts)
      for (int k = -1; k <= 1; ++k) {
        if (k != 0 && !wedge.periodic()) continue;
        const Vec3 yk = wedge.rotation(k)(y);
        if (norm(yk - x) >= d) continue;
        const int o = r.owner(y);
        ++checked;
        if (o != self) {
          EXPECT_TRUE(std::binary_search(near.begin(), near.end(), o))
              << r.describe() << ": rank " << o << " missing from x's ghost ranks";
        }
      }
  }
  EXPECT_GT(checked, static_cast<long>(pts.size()) * 3);
  EXPECT_LT(all, static_cast<long>(pts.size()) / 4) << "near() returns every rank: vacuous";
}

TEST(RankRegions, GhostRanksIncludeEveryRegionWithinReach) {
  const double d = 0.0025;
  const std::vector<Vec3> wedge_pts = cloud(1500, 0.0, 0.030, kPi / 2, 6);
  for (int ranks : {3, 4, 6})
    for (int bands : {1, 2, 3})
      expect_near_never_misses(RankRegions::layout(wedge_of(90), ranks, bands, wedge_pts), wedge_of(90), wedge_pts, d);
  const std::vector<Vec3> full = cloud(2000, 0.0, 0.030, 2 * kPi, 7);
  for (int bands : {1, 2}) expect_near_never_misses(RankRegions::layout(Wedge{}, 6, bands, full), Wedge{}, full, d);
}

}  // namespace
}  // namespace shz
