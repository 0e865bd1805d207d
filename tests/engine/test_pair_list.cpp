// PairList::resize_results (engine/pair_list.hpp): a new list's results
// sized to it, the overlap reset to 0 (unknown), and the storage grown to
// exactly the list's size. The memory target of issue #6 (<= 1 KiB per
// particle) is measured on the engine's capacities: a resize that doubled
// them on growth took the soft anchor from 790 to 1 009 B per particle over
// 20 000 steps, which the 200-step bench test could not see.
#include <gtest/gtest.h>

#include "engine/pair_list.hpp"

namespace shz {
namespace {

PairList list_of(std::size_t m) {
  PairList pl;
  pl.a.assign(m, 0);
  pl.b.assign(m, 1);
  pl.image.assign(m, 0);
  pl.history.assign(m, Vec3{});
  return pl;
}

TEST(PairList, ResultsGrowToExactlyTheListsSize) {
  PairList pl = list_of(1000);
  pl.resize_results();
  EXPECT_EQ(pl.force.size(), 1000u);
  EXPECT_EQ(pl.nxf.size(), 1000u);
  EXPECT_EQ(pl.overlap.size(), 1000u);
  for (std::size_t m : {1001u, 1500u, 2900u}) {  // rebuilds that each list a few more pairs
    pl.a.assign(m, 0);
    pl.resize_results();
    EXPECT_EQ(pl.force.size(), m);
    EXPECT_EQ(pl.force.capacity(), m) << "grown by more than the list";
    EXPECT_EQ(pl.nxf.capacity(), m);
    EXPECT_EQ(pl.overlap.capacity(), m);
  }
  // A shorter list keeps the storage; every overlap is 0 (unknown), which
  // makes the first evaluation write every pair's results.
  pl.overlap.assign(pl.overlap.size(), -1.0);
  pl.a.assign(700, 0);
  pl.resize_results();
  EXPECT_EQ(pl.force.size(), 700u);
  EXPECT_EQ(pl.force.capacity(), 2900u);
  for (double xi : pl.overlap) ASSERT_EQ(xi, 0.0);
}

}  // namespace
}  // namespace shz
