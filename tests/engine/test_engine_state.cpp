// An engine's state on its own (engine/engine_state.hpp): a save restored
// into a fresh engine continues the identical trajectory; the digest is a
// function of the physical state, not of the particles' order in memory,
// and sees a single changed bit; a damaged save is refused and leaves the
// state as it was.
#include <gtest/gtest.h>

#include <cstring>
#include <numeric>

#include "engine/engine_state.hpp"
#include "engine_fixtures.hpp"

namespace shz {
namespace {

TEST(EngineState, RestoredSaveContinuesTheIdenticalTrajectory) {
  const test::ShearedGas s(200, 23, 0.012);
  Engine a = s.engine();
  a.run(400);
  const DataBundle saved = a.save();
  Engine b = s.engine();
  b.restore(saved);
  EXPECT_EQ(b.digest(), a.digest());
  EXPECT_EQ(b.steps(), 400);
  // The save of the restored state is the same bundle, bit for bit.
  const DataBundle again = b.save();
  EXPECT_EQ(again.f64, saved.f64);
  EXPECT_EQ(again.i64, saved.i64);
  EXPECT_EQ(again.u8, saved.u8);
  a.run(300);
  b.run(300);
  EXPECT_EQ(b.digest(), a.digest());
  EXPECT_GT(a.rebuilds(), 2);  // rebuilds on both sides of the save
}

TEST(EngineState, DigestIsOfThePhysicalStateNotOfTheMemoryOrder) {
  const test::ShearedGas s(200, 23, 0.012);
  Engine e = s.engine();
  e.run(400);
  EngineState st;
  WallSet walls = s.walls;
  double damping = 0, dt = 0;
  restore_state(e.save(), st, walls, damping, dt);
  const int nw = walls.count();
  const std::string d = state_digest(st, nw);
  EXPECT_EQ(d, e.digest());
  // Reversed particle order, pair indices renumbered, pairs reversed: the same digest.
  EngineState r = st;
  std::vector<std::int32_t> order(r.p.size());
  std::iota(order.rbegin(), order.rend(), 0);
  r.p.permute(order);
  std::vector<std::int32_t> new_index(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) new_index[order[k]] = static_cast<std::int32_t>(k);
  for (auto& a : r.pairs.a) a = new_index[a];
  for (auto& b : r.pairs.b) b = new_index[b];
  std::reverse(r.pairs.a.begin(), r.pairs.a.end());
  std::reverse(r.pairs.b.begin(), r.pairs.b.end());
  std::reverse(r.pairs.history.begin(), r.pairs.history.end());
  EXPECT_EQ(state_digest(r, nw), d);
  // One bit of one velocity, of one spring, or the step count: another digest.
  EngineState v = st;
  std::uint64_t bits;
  std::memcpy(&bits, &v.p.v[7].y, 8);
  bits ^= 1;
  std::memcpy(&v.p.v[7].y, &bits, 8);
  EXPECT_NE(state_digest(v, nw), d);
  EngineState h = st;
  std::size_t q = 0;
  while (q < h.pairs.size() && h.pairs.history[q] == Vec3{}) ++q;
  ASSERT_LT(q, h.pairs.size()) << "no spring in the state: the test would test little";
  h.pairs.history[q].x = -h.pairs.history[q].x;
  EXPECT_NE(state_digest(h, nw), d);
  EngineState later = st;
  ++later.steps;
  EXPECT_NE(state_digest(later, nw), d);
}

TEST(EngineState, DamagedSaveIsRefusedAndTheStateKept) {
  const test::ShearedGas s(200, 23, 0.012);
  Engine e = s.engine();
  e.run(300);
  const std::string before = e.digest();
  const DataBundle good = e.save();
  DataBundle short_x = good;
  short_x.f64.at("engine/x").resize(short_x.f64.at("engine/x").size() - 3);
  DataBundle bad_pair = good;
  bad_pair.i64.at("engine/pair_b")[0] = static_cast<std::int64_t>(e.particles().size());
  DataBundle no_counters = good;
  no_counters.i64.erase("engine/counters");
  for (const DataBundle* b : {&short_x, &bad_pair, &no_counters}) {
    EXPECT_THROW(e.restore(*b), std::runtime_error);
    EXPECT_EQ(e.digest(), before);
    EXPECT_EQ(e.steps(), 300);
  }
  e.restore(good);
  EXPECT_EQ(e.digest(), before);
}

}  // namespace
}  // namespace shz
