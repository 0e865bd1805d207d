// The re-sort order of the particles (engine/locality_order.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <numeric>

#include "core/rng.hpp"
#include "engine/locality_order.hpp"

namespace shz {
namespace {

TEST(LocalityOrder, MortonCodeInterleavesXYZ) {
  // Bit k of x, y, z goes to bit 3k, 3k + 1, 3k + 2 (the definition).
  EXPECT_EQ(morton_code(1, 0, 0), 1u);
  EXPECT_EQ(morton_code(0, 1, 0), 2u);
  EXPECT_EQ(morton_code(0, 0, 1), 4u);
  EXPECT_EQ(morton_code(3, 3, 3), 63u);
  EXPECT_EQ(morton_code(5, 0, 0), 0b1000001u);
  EXPECT_EQ(morton_code(1 << 20, 0, 0), std::uint64_t{1} << 60);
  EXPECT_EQ(morton_code(0, 0, (1 << 21) - 1), spread_bits_3((1 << 21) - 1) << 2);
  // Past 21 bits the coordinate saturates (only locality is lost).
  EXPECT_EQ(morton_code(1 << 22, 0, 0), morton_code((1 << 21) - 1, 0, 0));
}

// Whether order is a permutation of 0..n-1 sorted by code, ties (equal
// codes) in their old order.
template <class Code>
void expect_stable_sort_by(const std::vector<std::int32_t>& order, std::size_t n, Code code) {
  std::vector<std::int32_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  std::vector<std::int32_t> iota(n);
  std::iota(iota.begin(), iota.end(), 0);
  ASSERT_EQ(sorted, iota);  // a permutation
  for (std::size_t k = 1; k < order.size(); ++k) {
    ASSERT_LE(code(order[k - 1]), code(order[k]));
    if (code(order[k - 1]) == code(order[k])) {
      ASSERT_LT(order[k - 1], order[k]);  // ties keep their order
    }
  }
}

TEST(LocalityOrder, AFlatBedIsSortedInSlabsAlongItsLongestAxis) {
  Rng rng(3);
  std::vector<Vec3> pts;
  for (int i = 0; i < 2000; ++i) pts.push_back({rng.uniform(0, 0.1), rng.uniform(0, 0.3), rng.uniform(0, 0.04)});
  pts.push_back(pts[5]);  // a tie: same cell as particle 5, after it
  const CellGrid g = CellGrid::around(pts, 0.003);
  ASSERT_GT(g.ny, g.nx);
  ASSERT_GT(g.nx, g.nz);
  ASSERT_TRUE(sorts_in_slabs(pts.size(), g));  // ~20 particles per slab of y
  std::vector<std::int32_t> order;
  locality_order(pts, g, order);
  // y slowest, then x, then z (the grid's fewest cells) fastest.
  expect_stable_sort_by(order, pts.size(), [&](std::int32_t i) {
    return std::array<int, 3>{g.cy(pts[i].y), g.cx(pts[i].x), g.cz(pts[i].z)};
  });
}

TEST(LocalityOrder, BigSlabsAreSortedAlongTheMortonCurve) {
  Rng rng(4);
  std::vector<Vec3> pts;
  // 3 x 3 x 3 cells: ~3 333 particles per slab, more than kMaxSlabParticles.
  for (int i = 0; i < 10000; ++i) pts.push_back({rng.uniform(0, 0.009), rng.uniform(0, 0.009), rng.uniform(0, 0.009)});
  const CellGrid g = CellGrid::around(pts, 0.003);
  ASSERT_EQ(g.nx, 3);
  ASSERT_FALSE(sorts_in_slabs(pts.size(), g));
  ASSERT_TRUE(sorts_in_slabs(3 * 2048, g));  // the limit itself still sorts in slabs
  std::vector<std::int32_t> order;
  locality_order(pts, g, order);
  expect_stable_sort_by(order, pts.size(),
                        [&](std::int32_t i) { return morton_code(g.cx(pts[i].x), g.cy(pts[i].y), g.cz(pts[i].z)); });
}

}  // namespace
}  // namespace shz
