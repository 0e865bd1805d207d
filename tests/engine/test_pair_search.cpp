// The Verlet list's build (engine/pair_search.hpp, run by Engine::rebuild)
// against brute force: every pair of particles closer than the skin (gap =
// distance - R_i - R_j), directly or through a wedge image, is listed
// exactly once, and no other. Brute force is the definition; the search's
// cell grid, its slab order (engine/locality_order.hpp, CellGrid::axes) and
// the wedge's images are what is checked. Also the wrap into the wedge, the
// images by their definition, and the list's order for any thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>
#include <vector>

#include <omp.h>

#include "core/constants.hpp"
#include "engine/locality_order.hpp"
#include "engine/pair_search.hpp"
#include "engine_fixtures.hpp"

namespace shz {
namespace {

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
  Particles p = test::random_bed(700, 1e-3, 0.03, 0.09, 0.01, 30 * kPi / 180, 11);
  const CellGrid g = CellGrid::around(p.x, 2 * 1.05e-3 + 3e-4);
  ASSERT_TRUE(sorts_in_slabs(p.size(), g));
  ASSERT_EQ(g.axes_by_length()[0], 0);  // x the longest axis
  check_bed(std::move(p), 30);
}

TEST(NeighbourList, ATallFullCellListsEveryPairWithinTheSkinOnce) {
  // No wedge; z the longest axis (30 mm across, 60 mm tall; 1 200 spheres:
  // ~15 % by exclusion volume).
  Particles p = test::random_bed(1200, 1e-3, 0.0, 0.015, 0.06, 2 * kPi, 12);
  const CellGrid g = CellGrid::around(p.x, 2 * 1.05e-3 + 3e-4);
  ASSERT_EQ(g.axes_by_length()[0], 2);
  check_bed(std::move(p), 360);
}


// The images by their definition: particle i gets a +1 image when it lies
// within `cut` of the face theta = 0 or of the axis, a -1 image when within
// `cut` of the face theta = alpha or of the axis; each is i turned by its
// turn.
TEST(PairSearch, WedgeImagesAreTheParticlesNearTheFacesTurned) {
  Wedge w;
  w.angle = kPi / 6;
  const Particles p = test::random_bed(300, 1e-3, 0.005, 0.05, 0.01, w.angle, 5);
  const double cut = 2.5e-3;
  WedgeImages img;
  wedge_images(p.x, w, cut, img);
  std::set<std::pair<int, int>> got;
  for (std::size_t k = 0; k < img.x.size(); ++k) {
    got.insert({img.src[k], img.turn[k]});
    EXPECT_EQ(img.x[k], w.rotation(img.turn[k])(p.x[img.src[k]]));
  }
  std::set<std::pair<int, int>> want;
  for (int i = 0; i < static_cast<int>(p.size()); ++i) {
    const Vec3& x = p.x[i];
    const bool axis = std::hypot(x.x, x.y) < cut;
    if (x.y < cut || axis) want.insert({i, 1});
    if (std::sin(w.angle) * x.x - std::cos(w.angle) * x.y < cut || axis) want.insert({i, -1});
  }
  EXPECT_EQ(got, want);
  EXPECT_GT(want.size(), 20u);
  WedgeImages none;
  wedge_images(p.x, Wedge{}, cut, none);  // the full cell: no faces
  EXPECT_TRUE(none.x.empty());
}

// Particles that left the sector come back turned by whole wedge angles,
// with their velocity, spin, force, torque and wall springs; the others
// are not touched.
TEST(PairSearch, WrapBringsEveryParticleBackIntoTheSector) {
  Wedge w;
  w.angle = kPi / 6;
  Particles p;
  const double angles[] = {0.1, -0.05, w.angle + 0.02, 3 * w.angle + 0.1, -2 * w.angle + 0.2};
  const int turns[] = {0, 1, -1, -3, 2};
  for (int i = 0; i < 5; ++i) {
    p.add(i, 0, 1e-3, 1000, {0.04 * std::cos(angles[i]), 0.04 * std::sin(angles[i]), 0.01});
    p.v.back() = {1, 2, 3};
    p.w.back() = {-1, 0.5, 2};
    p.f.back() = {0, 1, 0};
    p.t.back() = {1, 0, 0};
    p.wall_history[1].back() = {0, 0.5, 0.25};
  }
  const Particles before = p;
  std::vector<std::int8_t> wrap;
  wrap_into_wedge(p, w, wrap);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(wrap[i], turns[i]) << i;
    const RotZ r = w.rotation(turns[i]);
    EXPECT_EQ(p.x[i], r(before.x[i]));
    EXPECT_EQ(p.v[i], r(before.v[i]));
    EXPECT_EQ(p.w[i], r(before.w[i]));
    EXPECT_EQ(p.f[i], r(before.f[i]));
    EXPECT_EQ(p.t[i], r(before.t[i]));
    EXPECT_EQ(p.wall_history[1][i], r(before.wall_history[1][i]));
    const double th = std::atan2(p.x[i].y, p.x[i].x);
    EXPECT_TRUE(th >= 0 && th < w.angle) << i << ": theta " << th;
  }
}

// The list is in generator order (PairList::generator nondecreasing), a the
// smaller id, and the same on 1 and 3 threads, pair for pair.
TEST(PairSearch, ListIsInGeneratorOrderAndTheSameOnAnyThreads) {
  Wedge w;
  w.angle = kPi / 6;
  const Particles p = test::random_bed(700, 1e-3, 0.03, 0.09, 0.01, w.angle, 11);
  const double cell = 2 * 1.05e-3 + 3e-4;
  WedgeImages img;
  wedge_images(p.x, w, cell, img);
  const int saved = omp_get_max_threads();
  PairList lists[2];
  const int threads[2] = {1, 3};
  for (int k = 0; k < 2; ++k) {
    omp_set_num_threads(threads[k]);
    search_pairs(p, img, cell, 3e-4, filter_candidates_scalar, lists[k]);
  }
  omp_set_num_threads(saved);
  const PairList& l = lists[0];
  ASSERT_GT(l.size(), 200u);
  EXPECT_EQ(l.a, lists[1].a);
  EXPECT_EQ(l.b, lists[1].b);
  EXPECT_EQ(l.image, lists[1].image);
  long through_images = 0;
  for (std::size_t q = 0; q < l.size(); ++q) {
    if (q > 0) {
      EXPECT_LE(l.generator(q - 1), l.generator(q)) << q;
    }
    EXPECT_LT(p.id[l.a[q]], p.id[l.b[q]]) << q;
    through_images += l.image[q] != 0;
  }
  EXPECT_GT(through_images, 5);
  expect_list_is_brute_force(p, l, w, 3e-4);
}

}  // namespace
}  // namespace shz
