// Tangential contact history: survives pair-list rebuilds and periodic-wedge
// crossings unchanged, and is erased when a contact opens.
#include <gtest/gtest.h>

#include <algorithm>

#include "core/constants.hpp"
#include "engine_fixtures.hpp"

namespace shz {
namespace {

// Two spheres pressed together and dragged sideways at constant speed; returns
// the tangential elastic force on particle 0 after `steps`, rotated back to
// the frame of the unrotated setup.
struct DragResult {
  Vec3 history;
  long rebuilds;
  std::string digest;
};

// swap_indices: id 1 is particle 0 and id 0 particle 1, so that the pair's a
// (the smaller id) has the larger index.
DragResult drag_pair(double wedge_deg, double place_angle, bool rebuild_every_step, long steps,
                     bool swap_indices = false) {
  const Material m = test::soft_material(0.5);
  const PairTable table = test::single_species_table(m, 4.1e-6);
  Particles p;
  const double R = 1.25e-3, r0 = 0.04;
  // Pair along the radial direction at angle place_angle, slightly overlapping;
  // both move tangentially (across the wedge face) with different speeds so the
  // contact shears. A huge density makes the contact forces negligible for the
  // motion, so the pair stays in contact on straight paths.
  const RotZ rot = RotZ::angle(place_angle);
  const int i0 = swap_indices ? 1 : 0, i1 = 1 - i0;
  for (int i = 0; i < 2; ++i) {
    if (i == i0) p.add(0, 0, R, 1e9, rot(Vec3{r0, 0, 0.02}));
    else p.add(1, 0, R, 1e9, rot(Vec3{r0 + 2 * R - 2e-5, 0, 0.02}));
  }
  p.v[i0] = rot(Vec3{0, 0.010, 0});
  p.v[i1] = rot(Vec3{0, 0.011, 0});
  EngineConfig cfg;
  cfg.dt = 1e-5;
  cfg.skin = 2e-4;
  cfg.gravity = {0, 0, 0};
  Wedge w;
  w.angle = wedge_deg * kPi / 180;
  WallSet none;
  Engine e(std::move(p), none, w, table, cfg);
  for (long k = 0; k < steps; ++k) {
    if (rebuild_every_step) e.invalidate();
    e.step();
  }
  // History lives on the pair, in the frame of the smaller id (0). Undo the
  // placement rotation and any wrap the particle had (its current angle).
  const Particles& q = e.particles();
  const Vec3 x0 = q.x[q.id[0] == 0 ? 0 : 1];
  const double ang = std::atan2(x0.y, x0.x);
  Vec3 h{};
  for (std::size_t t = 0; t < e.pairs().size(); ++t) h = e.pairs().history[t];
  // Express in the particle's local (e_r, e_theta, z) basis: frame-independent.
  const Vec3 er{std::cos(ang), std::sin(ang), 0}, et{-std::sin(ang), std::cos(ang), 0};
  return {Vec3{dot(h, er), dot(h, et), h.z}, e.rebuilds(), e.digest()};
}

TEST(ContactHistory, SurvivesRebuildsUnchanged) {
  const DragResult a = drag_pair(360, 0.3, false, 400);
  const DragResult b = drag_pair(360, 0.3, true, 400);
  EXPECT_GT(b.rebuilds, 300);
  EXPECT_GT(norm(a.history), 0.0);
  // Rebuilding re-creates the pair and carries the history over by id; with
  // one pair the arithmetic is identical, so the results are bit-identical.
  EXPECT_EQ(a.history, b.history);
  EXPECT_EQ(a.digest, b.digest);
}

TEST(ContactHistory, SurvivesWedgeCrossingUnchanged) {
  // The pair starts just below theta = 90 degrees of a 90-degree wedge and is
  // dragged across the face (it wraps to theta ~ 0); the same motion in the
  // full cell is the reference. In local cylindrical components the histories
  // agree to round-off (the wrap rotates vectors by 90 degrees exactly in
  // exact arithmetic; cos/sin of pi/2 carry ~1e-16 error).
  const double start = 90.0 * kPi / 180 - 1.0e-4;
  const DragResult full = drag_pair(360, start, false, 1500);
  const DragResult wedge = drag_pair(90, start, false, 1500);
  ASSERT_GT(norm(full.history), 0.0);
  EXPECT_NEAR(wedge.history.x, full.history.x, 1e-9 * norm(full.history));
  EXPECT_NEAR(wedge.history.y, full.history.y, 1e-9 * norm(full.history));
  EXPECT_NEAR(wedge.history.z, full.history.z, 1e-9 * norm(full.history));
  // The same with the smaller id at the larger index, rebuilt every step:
  // at the rebuilds where one of the two has wrapped and the other not, the
  // pair meets through an image, and the search lists it from the other
  // particle (PairList::generator), where the carry-over must look for its
  // history too.
  const DragResult swapped = drag_pair(90, start, true, 1500, true);
  ASSERT_GT(swapped.rebuilds, 1000);
  EXPECT_NEAR(swapped.history.x, full.history.x, 1e-9 * norm(full.history));
  EXPECT_NEAR(swapped.history.y, full.history.y, 1e-9 * norm(full.history));
  EXPECT_NEAR(swapped.history.z, full.history.z, 1e-9 * norm(full.history));
}

TEST(ContactHistory, ErasedWhenContactOpens) {
  const Material m = test::soft_material(0.5);
  const PairTable table = test::single_species_table(m, 0.0);
  Particles p;
  p.add(0, 0, 1e-3, 1017, {0.04, 0, 0.02});
  p.add(1, 0, 1e-3, 1017, {0.04 + 2e-3 - 1e-5, 0, 0.02});
  p.v[0] = {-0.01, 0.005, 0};  // separating and shearing
  EngineConfig cfg;
  cfg.dt = 1e-5;
  cfg.skin = 2e-4;
  cfg.gravity = {0, 0, 0};
  Engine e(std::move(p), WallSet{}, Wedge{}, table, cfg);
  e.step();
  ASSERT_EQ(e.pairs().size(), 1u);
  EXPECT_GT(norm(e.pairs().history[0]), 0.0);
  e.run(200);  // 2 mm apart now
  for (std::size_t t = 0; t < e.pairs().size(); ++t) EXPECT_EQ(e.pairs().history[t], Vec3{});
}


// Many isolated touching pairs flying fast in all directions, so that the
// cell order changes between rebuilds: an engine that re-sorts its particles
// at every rebuild must carry every history to the pair's new indices. Each
// particle has one contact, so its force is a single term and the summation
// order cannot matter: with and without re-sorting the runs are bit-identical
// if, and only if, every history followed its pair.
TEST(ContactHistory, SurvivesReSortingUnchanged) {
  const Material m = test::soft_material(0.5);
  const PairTable table = test::single_species_table(m, 4.1e-6);
  Particles p;
  Rng rng(7);
  const double R = 1.0e-3;
  for (int k = 0; k < 40; ++k) {
    // Pair k on a 5 x 8 lattice 20 mm apart, axis random, centres 2R - 2 um apart.
    const Vec3 c{0.02 * (k % 5), 0.02 * (k / 5), 0.05};
    const double th = rng.uniform(0, 6.283185307179586), ph = rng.uniform(0.3, 2.8);
    const Vec3 axis{std::sin(ph) * std::cos(th), std::sin(ph) * std::sin(th), std::cos(ph)};
    const Vec3 vel{rng.uniform(-15, 15), rng.uniform(-15, 15), rng.uniform(-15, 15)};  // m/s: a cell in ~15 steps
    const Vec3 shear = cross(axis, Vec3{0, 0, 1}) * 0.02;
    p.add(2 * k, 0, R, 1e9, c - (R - 1e-6) * axis);
    p.add(2 * k + 1, 0, R, 1e9, c + (R - 1e-6) * axis);
    p.v[2 * k] = vel;
    p.v[2 * k + 1] = vel + shear;
  }
  EngineConfig cfg;
  cfg.dt = 1e-5;
  cfg.skin = 2e-4;
  cfg.gravity = {0, 0, 0};
  EngineConfig sorted = cfg, unsorted = cfg;
  sorted.sort_every = 1;
  unsorted.sort_every = 1 << 30;
  Engine a(p, WallSet{}, Wedge{}, table, sorted);
  Engine b(p, WallSet{}, Wedge{}, table, unsorted);
  bool order_changed = false;
  for (int k = 0; k < 30; ++k) {
    a.invalidate();
    b.invalidate();
    a.step();
    b.step();
    order_changed = order_changed || a.particles().id != b.particles().id;
  }
  ASSERT_TRUE(order_changed);  // else the test would test nothing
  double touching = 0;
  for (std::size_t t = 0; t < a.pairs().size(); ++t) touching += norm(a.pairs().history[t]) > 0;
  EXPECT_EQ(touching, 40);
  EXPECT_EQ(a.digest(), b.digest());
}

// The carry-over walks the old list by generator (PairList::generator), the
// order every list the engine builds is in; a list out of that order (here: a
// restored state whose pairs were reversed) takes the lookup by a instead.
// Both must carry every history to the same new pair: after one rebuild from
// the same state the two engines are bit-identical. A dense packing sheared by
// its floor, so that many histories are nonzero. (No wedge here: a gas can
// reach the axis, where a particle may see a partner and its image at once and
// then one (a, b) has two histories; the shear cell's core cylinder rules that
// out, and SurvivesWedgeCrossingUnchanged covers the images.)
TEST(ContactHistory, CarryOverDoesNotDependOnTheOldListsOrder) {
  const Material m = test::soft_material(0.3);
  const PairTable table = test::single_species_table(m, 4.1e-6);
  Particles p = test::random_gas(400, 1.2e-3, 0.015, 0.03, 0.3, 11);
  EngineConfig cfg;
  cfg.dt = 2e-6;
  cfg.skin = 2e-4;
  cfg.gravity = {0, 0, -200};
  const Wedge wd;  // the whole circle
  WallSet walls = test::cylinder_walls(0.015);
  walls.floors[0].omega_inner = walls.floors[0].omega_outer = 5;
  Engine e(p, walls, wd, table, cfg);
  e.run(6000);
  long touching = 0;
  for (std::size_t q = 0; q < e.pairs().size(); ++q) touching += !(e.pairs().history[q] == Vec3{});
  ASSERT_GT(touching, 150);  // else the test would test little
  const DataBundle saved = e.save();
  const DataBundle reversed = test::with_pairs_reversed(saved);
  Engine in_order(p, walls, wd, table, cfg), out_of_order(p, walls, wd, table, cfg);
  in_order.restore(saved);
  out_of_order.restore(reversed);
  in_order.invalidate();
  out_of_order.invalidate();
  in_order.step();
  out_of_order.step();
  EXPECT_EQ(in_order.digest(), out_of_order.digest());
  // And both continue the uninterrupted run's trajectory (the same rebuild).
  e.invalidate();
  e.step();
  EXPECT_EQ(in_order.digest(), e.digest());
}

}  // namespace
}  // namespace shz
