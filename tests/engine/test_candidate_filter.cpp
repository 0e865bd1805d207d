// The neighbour search's candidate test (engine/candidate_filter.hpp): the
// scalar test against its definition on hand-made items, and the 8-wide
// (AVX-512) and 4-wide (AVX2) tests against the scalar one, item for item,
// on random runs of every length (the masked tails), with wedge images,
// glued items and distances exactly at the cut-off. The engine-level check
// is PairKernel.EveryWidthGivesTheScalarBits, whose AVX-512 and AVX2 engines
// search with the wide tests.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "engine/candidate_filter.hpp"

namespace shz {
namespace {

struct Item {
  double x, y, z, r;
  std::int64_t id;
  std::int32_t j;
  std::int8_t image;
  bool free;
};

BinnedItems binned(const std::vector<Item>& items) {
  BinnedItems b;
  b.resize(items.size());
  for (std::size_t t = 0; t < items.size(); ++t) {
    b.x[t] = items[t].x;
    b.y[t] = items[t].y;
    b.z[t] = items[t].z;
    b.radius[t] = items[t].r;
    b.id[t] = items[t].id;
    b.j[t] = items[t].j;
    b.image[t] = items[t].image;
    b.free[t] = items[t].free ? 1 : 0;
  }
  return b;
}

std::vector<std::int32_t> run_filter(CandidateFilterFn f, const BinnedItems& b, const CandidateQuery& q,
                                     const std::vector<int>& runs) {
  int total = 0;
  for (std::size_t k = 0; k < runs.size(); k += 2) total += runs[k + 1] - runs[k];
  std::vector<std::int32_t> sel(static_cast<std::size_t>(total + kSelPad), -1);
  const int m = f(BinnedView(b), q, runs.data(), static_cast<int>(runs.size() / 2), sel.data());
  sel.resize(static_cast<std::size_t>(m));
  return sel;
}

CandidateQuery query_at_origin() {
  CandidateQuery q;
  q.radius = 1.0;
  q.skin = 0.25;
  q.id = 100;
  q.i = 10;
  q.free = true;
  return q;
}

// Each item tests one clause of the definition; the expected list follows
// from it by hand (cut-off R_i + R_j + skin = 1 + 1 + 0.25 = 2.25).
TEST(CandidateFilter, ScalarFollowsTheDefinition) {
  const std::vector<Item> items = {
      {2.0, 0, 0, 1.0, 7, 11, 0, true},      // 0: near, j > i: pair
      {2.3, 0, 0, 1.0, 7, 12, 0, true},      // 1: 2.3 > 2.25: apart
      {2.25, 0, 0, 1.0, 7, 13, 0, true},     // 2: exactly at the cut-off (2.25^2 exact): pair
      {1.0, 0, 0, 1.0, 7, 9, 0, true},       // 3: j < i: listed from j's side
      {1.0, 1.0, 0, 1.0, 200, 10, 1, true},  // 4: i's own image, j == i: never
      {1.0, 0, 1.0, 1.0, 200, 3, -1, true},  // 5: image, id_i 100 <= 200: pair
      {0, 1.0, 0, 1.0, 50, 30, 1, true},     // 6: image, id_i 100 > 50: listed from the other side
      {0, 0, 1.0, 1.0, 100, 31, 1, true},    // 7: image, equal ids: pair
      {0, 0, -1.0, 1.0, 7, 14, 0, false},    // 8: glued partner of a free particle: pair
  };
  const BinnedItems b = binned(items);
  CandidateQuery q = query_at_origin();
  const std::vector<int> all = {0, static_cast<int>(items.size())};
  EXPECT_EQ(run_filter(filter_candidates_scalar, b, q, all), (std::vector<std::int32_t>{0, 2, 5, 7, 8}));
  // A glued particle pairs only with free ones.
  q.free = false;
  EXPECT_EQ(run_filter(filter_candidates_scalar, b, q, all), (std::vector<std::int32_t>{0, 2, 5, 7}));
  // Runs in order, each in item order; an empty run adds nothing.
  q.free = true;
  EXPECT_EQ(run_filter(filter_candidates_scalar, b, q, {5, 9, 3, 3, 0, 3}), (std::vector<std::int32_t>{5, 7, 8, 0, 2}));
  // A NaN distance is not "greater than the cut-off": such a pair is listed
  // (the search always did so; the run's health check reports the NaN).
  std::vector<Item> nan_item = {{std::numeric_limits<double>::quiet_NaN(), 0, 0, 1.0, 7, 11, 0, true}};
  EXPECT_EQ(run_filter(filter_candidates_scalar, binned(nan_item), q, {0, 1}), (std::vector<std::int32_t>{0}));
}

// A wide test against the scalar one on random items and runs.
void expect_scalar_lists(CandidateFilterFn wide_filter) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> pos(-3.0, 3.0), rad(0.5, 1.2);
  std::uniform_int_distribution<int> small(0, 20);
  const int n = 600;
  std::vector<Item> items(static_cast<std::size_t>(n));
  for (int t = 0; t < n; ++t) {
    Item& it = items[static_cast<std::size_t>(t)];
    it = {pos(rng), pos(rng), pos(rng), rad(rng), small(rng), small(rng), static_cast<std::int8_t>(small(rng) % 3 - 1),
          small(rng) % 4 != 0};
    // Every tenth item exactly at the cut-off from the origin along x: 1 + r + 0.25 (exact in binary for r = 0.75).
    if (t % 10 == 0) it = {2.0, 0, 0, 0.75, it.id, it.j, it.image, it.free};
  }
  const BinnedItems b = binned(items);
  long passed = 0;
  for (int trial = 0; trial < 400; ++trial) {
    CandidateQuery q = query_at_origin();
    q.x = trial % 10 == 0 ? 0.0 : pos(rng) / 3;
    q.y = trial % 10 == 0 ? 0.0 : pos(rng) / 3;
    q.z = trial % 10 == 0 ? 0.0 : pos(rng) / 3;
    q.i = small(rng);
    q.id = small(rng);
    q.free = trial % 3 != 0;
    // 1 to 9 runs of 0 to 40 items each, anywhere (so some end at the array's end).
    std::vector<int> runs;
    const int n_runs = 1 + trial % 9;
    for (int k = 0; k < n_runs; ++k) {
      const int len = (trial * 7 + k * 13) % 41;
      const int t0 = (trial * 31 + k * 97) % (n - len + 1);
      runs.push_back(t0);
      runs.push_back(t0 + len);
    }
    const auto wide = run_filter(wide_filter, b, q, runs);
    const auto narrow = run_filter(filter_candidates_scalar, b, q, runs);
    EXPECT_EQ(wide, narrow) << "trial " << trial;
    passed += static_cast<long>(narrow.size());
  }
  // The comparison means something only if items pass and fail.
  EXPECT_GT(passed, 200);
}

TEST(CandidateFilter, EightWideTestGivesTheScalarLists) {
  if (candidate_filter_function(PairKernel::AVX512) != filter_candidates_w8)
    GTEST_SKIP() << "no AVX-512 filter on this CPU or build";
  expect_scalar_lists(filter_candidates_w8);
}

TEST(CandidateFilter, FourWideTestGivesTheScalarLists) {
  if (candidate_filter_function(PairKernel::AVX2) != filter_candidates_w4)
    GTEST_SKIP() << "no AVX2 filter on this CPU or build";
  expect_scalar_lists(filter_candidates_w4);
}

}  // namespace
}  // namespace shz
