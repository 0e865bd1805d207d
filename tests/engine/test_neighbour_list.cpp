// The Verlet list the engine builds (Engine::rebuild) against brute force:
// every pair of particles closer than the skin (gap = distance - R_i - R_j),
// directly or through a wedge image, is listed exactly once, and no other.
// Brute force is the definition; the search's cell grid, its slab order
// (engine/locality_order.hpp, CellGrid::axes) and the wedge's images are
// what is checked.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>
#include <vector>

#include "core/constants.hpp"
#include "engine/locality_order.hpp"
#include "engine_fixtures.hpp"

namespace shz {
namespace {

// Like test::random_gas (engine_fixtures.hpp), but at rest, in an annulus
// (an inner radius, to keep clear of the wedge's axis) and packed closer.
// Non-overlapping spheres of radius R +- 5 % (centres at least 2.12 R apart,
// so that many gaps fall below the skin) at radii [r0, r1) and heights
// (R, zmax) of a sector, placed one by one at random: keep the volume
// fraction of the 1.06 R exclusion spheres well below the ~38 % where such
// a placement jams.
Particles random_bed(int n, double R, double r0, double r1, double zmax, double sector, std::uint64_t seed) {
  Particles p;
  Rng rng(seed);
  while (static_cast<int>(p.size()) < n) {
    const double r = std::sqrt(rng.uniform(r0 * r0, r1 * r1));
    const double th = rng.uniform(0, sector);
    const Vec3 x{r * std::cos(th), r * std::sin(th), rng.uniform(R, zmax - R)};
    bool ok = true;
    for (std::size_t j = 0; j < p.size() && ok; ++j) ok = norm(p.x[j] - x) > 2.12 * R;
    if (ok) p.add(static_cast<std::int64_t>(p.size()), 0, R * rng.uniform(0.95, 1.05), 1017, x);
  }
  return p;
}

// A pair as (smaller index, larger index, image that turns the larger one's
// position to meet the smaller one's): a listed (a, b, k) means |x_a - R_k x_b|.
using PairKey = std::tuple<int, int, int>;
PairKey key_of(int a, int b, int k) { return a < b ? PairKey{a, b, k} : PairKey{b, a, -k}; }

void expect_list_is_brute_force(const Particles& p, const PairList& list, const Wedge& w, double skin) {
  std::set<PairKey> listed;
  for (std::size_t q = 0; q < list.size(); ++q)
    EXPECT_TRUE(listed.insert(key_of(list.a[q], list.b[q], list.image[q])).second) << "listed twice, pair " << q;
  const std::vector<int> images = w.periodic() ? std::vector<int>{0, 1, -1} : std::vector<int>{0};
  std::set<PairKey> expected;
  long near_the_skin = 0;
  const int n = static_cast<int>(p.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (const int k : images) {
        const double gap = norm(p.x[i] - w.rotation(k)(p.x[j])) - p.radius[i] - p.radius[j];
        // Exactly at the skin either answer is right; random beds do not go there.
        if (std::abs(gap - skin) < 1e-9 * skin) ++near_the_skin;
        if (gap < skin) expected.insert(PairKey{i, j, k});
      }
  EXPECT_EQ(near_the_skin, 0);
  ASSERT_GE(expected.size(), 200u);  // enough pairs to matter (226 and 227 in the beds below)
  std::vector<PairKey> missing, extra;
  std::set_difference(expected.begin(), expected.end(), listed.begin(), listed.end(), std::back_inserter(missing));
  std::set_difference(listed.begin(), listed.end(), expected.begin(), expected.end(), std::back_inserter(extra));
  EXPECT_TRUE(missing.empty()) << missing.size() << " pairs within the skin not listed";
  EXPECT_TRUE(extra.empty()) << extra.size() << " listed pairs beyond the skin";
}

// Nothing moves (no gravity, no velocities, no overlaps): after one step the
// positions are those the list was built from.
void check_bed(Particles p, double sector_deg) {
  EngineConfig cfg;
  cfg.dt = 1e-6;
  cfg.gravity = {0, 0, 0};
  cfg.skin = 3e-4;
  Wedge w;
  w.angle = sector_deg * kPi / 180;
  Engine e(std::move(p), WallSet{}, w, test::single_species_table(test::soft_material(), 0), cfg);
  e.step();
  ASSERT_EQ(e.rebuilds(), 1);
  expect_list_is_brute_force(e.particles(), e.pairs(), e.wedge(), cfg.skin);
}

TEST(NeighbourList, AFlatWedgeListsEveryPairWithinTheSkinOnce) {
  // 30 degrees, r from 30 to 90 mm, 10 mm deep (700 spheres: ~23 % by
  // exclusion volume): x from 26 to 90 mm, ~27 slabs of 2.4 mm cells with
  // ~26 particles each, so the slab order holds; the inner radius keeps clear of the axis, where a particle
  // could meet its own image.
  Particles p = random_bed(700, 1e-3, 0.03, 0.09, 0.01, 30 * kPi / 180, 11);
  const CellGrid g = CellGrid::around(p.x, 2 * 1.05e-3 + 3e-4);
  ASSERT_TRUE(sorts_in_slabs(p.size(), g));
  ASSERT_EQ(g.axes_by_length()[0], 0);  // x the longest axis
  check_bed(std::move(p), 30);
}

TEST(NeighbourList, ATallFullCellListsEveryPairWithinTheSkinOnce) {
  // No wedge; z the longest axis (30 mm across, 60 mm tall; 1 200 spheres:
  // ~15 % by exclusion volume).
  Particles p = random_bed(1200, 1e-3, 0.0, 0.015, 0.06, 2 * kPi, 12);
  const CellGrid g = CellGrid::around(p.x, 2 * 1.05e-3 + 3e-4);
  ASSERT_EQ(g.axes_by_length()[0], 2);
  check_bed(std::move(p), 360);
}

}  // namespace
}  // namespace shz
