// The re-sort order of the particles (engine/locality_order.hpp).
#include <gtest/gtest.h>

#include <algorithm>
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

TEST(LocalityOrder, IsAStablePermutationAlongTheCurve) {
  Rng rng(3);
  std::vector<Vec3> pts;
  for (int i = 0; i < 2000; ++i) pts.push_back({rng.uniform(0, 0.3), rng.uniform(0, 0.1), rng.uniform(0, 0.04)});
  pts.push_back(pts[5]);  // a tie: same cell as particle 5, after it
  const CellGrid g = CellGrid::around(pts, 0.003);
  std::vector<std::int32_t> order;
  locality_order(pts, g, order);
  std::vector<std::int32_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  std::vector<std::int32_t> iota(pts.size());
  std::iota(iota.begin(), iota.end(), 0);
  ASSERT_EQ(sorted, iota);  // a permutation
  const auto code = [&](std::int32_t i) { return morton_code(g.cx(pts[i].x), g.cy(pts[i].y), g.cz(pts[i].z)); };
  for (std::size_t k = 1; k < order.size(); ++k) {
    ASSERT_LE(code(order[k - 1]), code(order[k]));
    if (code(order[k - 1]) == code(order[k])) {
      ASSERT_LT(order[k - 1], order[k]);  // ties keep their order
    }
  }
}

}  // namespace
}  // namespace shz
