// The carry-over of contact springs across a rebuild (engine/history_carry.hpp)
// on its own: every new pair gets the spring of the old pair of the same two
// particles (by id), turned with a's wrap, or zero; through a re-sort, across
// wedge faces, and for a list out of generator order (the bucketed path).
// The definition checked against is a map from the pair's ids to its spring.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <random>

#include "core/constants.hpp"
#include "engine/history_carry.hpp"
#include "engine/pair_search.hpp"
#include "engine_fixtures.hpp"

namespace shz {
namespace {

using IdPair = std::pair<std::int64_t, std::int64_t>;

// A bed in a 30-degree wedge (an annulus clear of the axis, where a
// particle could meet both images of a partner) and its list, with a spring on every
// third pair (distinct values, so that a spring carried to the wrong pair
// shows).
struct Bed {
  Particles p;
  Wedge wedge;
  PairList list;
  double cell = 0;
};
Bed make_bed() {
  Bed b;
  b.wedge.angle = kPi / 6;
  b.p = test::random_bed(300, 1.0e-3, 0.03, 0.06, 0.01, b.wedge.angle, 21);
  b.cell = 2 * 1.05e-3 + 6e-4;
  WedgeImages img;
  wedge_images(b.p.x, b.wedge, b.cell, img);
  search_pairs(b.p, img, b.cell, 6e-4, filter_candidates_scalar, b.list);
  b.list.history.assign(b.list.size(), Vec3{});
  for (std::size_t q = 0; q < b.list.size(); q += 3) b.list.history[q] = {1.0 + q, -0.5 * q, 0.25};
  return b;
}

std::map<IdPair, Vec3> springs_by_id(const Particles& p, const PairList& l) {
  std::map<IdPair, Vec3> m;
  for (std::size_t q = 0; q < l.size(); ++q)
    if (!(l.history[q] == Vec3{})) m[{p.id[l.a[q]], p.id[l.b[q]]}] = l.history[q];
  return m;
}

// The new list's springs against the old ones by id (turned by `turn` of a's id).
void expect_carried(const std::map<IdPair, Vec3>& old, const Particles& p, const PairList& l, const Wedge& w,
                    const std::map<std::int64_t, int>& turn = {}) {
  long carried = 0;
  for (std::size_t q = 0; q < l.size(); ++q) {
    const IdPair k{p.id[l.a[q]], p.id[l.b[q]]};
    const auto it = old.find(k);
    Vec3 want{};
    if (it != old.end()) {
      const auto t = turn.find(k.first);
      want = w.rotation(t == turn.end() ? 0 : t->second)(it->second);
      ++carried;
    }
    EXPECT_EQ(l.history[q], want) << "pair " << k.first << "-" << k.second;
  }
  EXPECT_GT(carried, 50) << "too few springs to test much";
}

TEST(HistoryCarry, ThroughAReSortEverySpringFollowsItsPair) {
  Bed b = make_bed();
  const auto old = springs_by_id(b.p, b.list);
  std::vector<std::int8_t> wrap(b.p.size(), 0);
  KeptHistories kept;
  kept.keep(b.list, wrap, b.wedge);
  EXPECT_TRUE(kept.by_generator());
  EXPECT_EQ(kept.size(), old.size());
  // Any permutation is a re-sort: a shuffled one.
  std::vector<std::int32_t> order(b.p.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(3));
  b.p.permute(order);
  kept.renumber(order);
  WedgeImages img;
  wedge_images(b.p.x, b.wedge, b.cell, img);
  search_pairs(b.p, img, b.cell, 6e-4, filter_candidates_scalar, b.list);
  kept.carry_to(b.list, &order, wrap);
  expect_carried(old, b.p, b.list, b.wedge);
}

TEST(HistoryCarry, ParticlesWrappedThroughAFaceKeepTheirSpringsTurned) {
  Bed b = make_bed();
  const auto old = springs_by_id(b.p, b.list);
  // Turn every particle near the face theta = 0 to just below it: the
  // wrap brings it back by +1 wedge angle, and its pairs across the face now
  // meet the other way round (another generator).
  std::map<std::int64_t, int> turn;
  for (std::size_t i = 0; i < b.p.size(); ++i) {
    Vec3& x = b.p.x[i];
    if (x.y > 1.5e-3) continue;
    const double r = std::hypot(x.x, x.y);
    x = {r * std::cos(-1e-4), r * std::sin(-1e-4), x.z};
    turn[b.p.id[i]] = 1;
  }
  ASSERT_GT(turn.size(), 10u);
  std::vector<std::int8_t> wrap;
  wrap_into_wedge(b.p, b.wedge, wrap);
  for (std::size_t i = 0; i < b.p.size(); ++i) EXPECT_EQ(wrap[i], turn.count(b.p.id[i]) ? 1 : 0) << i;
  KeptHistories kept;
  kept.keep(b.list, wrap, b.wedge);
  WedgeImages img;
  wedge_images(b.p.x, b.wedge, b.cell, img);
  search_pairs(b.p, img, b.cell, 6e-4, filter_candidates_scalar, b.list);
  kept.carry_to(b.list, nullptr, wrap);
  // Only springs of pairs still listed can be carried: compare those.
  std::map<IdPair, Vec3> still;
  for (std::size_t q = 0; q < b.list.size(); ++q) {
    const IdPair k{b.p.id[b.list.a[q]], b.p.id[b.list.b[q]]};
    if (old.count(k)) still[k] = old.at(k);
  }
  expect_carried(still, b.p, b.list, b.wedge, turn);
}

TEST(HistoryCarry, AListOutOfGeneratorOrderIsCarriedAlike) {
  Bed b = make_bed();
  const auto old = springs_by_id(b.p, b.list);
  PairList reversed = b.list;
  std::reverse(reversed.a.begin(), reversed.a.end());
  std::reverse(reversed.b.begin(), reversed.b.end());
  std::reverse(reversed.image.begin(), reversed.image.end());
  std::reverse(reversed.history.begin(), reversed.history.end());
  std::vector<std::int8_t> wrap(b.p.size(), 0);
  KeptHistories kept;
  kept.keep(reversed, wrap, b.wedge);
  EXPECT_FALSE(kept.by_generator());
  PairList fresh = b.list;
  kept.carry_to(fresh, nullptr, wrap);
  expect_carried(old, b.p, fresh, b.wedge);
}

}  // namespace
}  // namespace shz
