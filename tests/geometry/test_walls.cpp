// The walls (geometry/walls.hpp) by their definitions: overlap, the normal
// into the particle, the contact point on the wall and the wall's velocity
// there, on either side of the floor's split and of a cylinder.
#include <gtest/gtest.h>

#include <cmath>

#include "geometry/walls.hpp"

namespace shz {
namespace {

TEST(FloorPlane, TouchesFromAboveWithTheVelocityOfItsPart) {
  FloorPlane f;
  f.z0 = 0.01;
  f.split_radius = 0.05;
  f.omega_inner = 0.5;
  f.omega_outer = 0;
  const WallTouch out = f.touch({0.0, 0.051, 0.0105}, 1e-3);  // outside the split: still
  EXPECT_NEAR(out.xi, 0.5e-3, 1e-15);
  EXPECT_EQ(out.n, (Vec3{0, 0, 1}));
  EXPECT_EQ(out.point, (Vec3{0.0, 0.051, 0.01}));
  EXPECT_EQ(out.v_wall, (Vec3{0, 0, 0}));
  const WallTouch in = f.touch({0.049, 0.0, 0.0105}, 1e-3);  // inside: turning at 0.5 rad/s
  EXPECT_EQ(in.v_wall, (Vec3{-0.5 * 0.0, 0.5 * 0.049, 0}));
  EXPECT_LE(f.touch({0, 0, 0.0115}, 1e-3).xi, 0.0);  // above: no contact
}

TEST(AxialCylinder, OuterWallPushesInwardAndCoreOutward) {
  AxialCylinder outer;
  outer.radius = 0.075;
  outer.contain_inside = true;
  outer.omega = 0;
  const WallTouch o = outer.touch({0.0, 0.0745, 0.02}, 1e-3);
  EXPECT_NEAR(o.xi, 0.5e-3, 1e-15);
  EXPECT_EQ(o.n, (Vec3{-0.0, -1.0, 0.0}));
  EXPECT_EQ(o.point, (Vec3{0.0, 0.075, 0.02}));
  AxialCylinder core;
  core.radius = 0.01;
  core.contain_inside = false;
  core.omega = 2.0;
  const WallTouch c = core.touch({0.0106, 0.0, 0.0}, 1e-3);
  EXPECT_NEAR(c.xi, 0.4e-3, 1e-15);
  EXPECT_EQ(c.n, (Vec3{1, 0, 0}));
  EXPECT_EQ(c.v_wall, (Vec3{-0.0, 2.0 * 0.01, 0.0}));
  // On the axis the normal is undefined: no contact.
  EXPECT_EQ(core.touch({0, 0, 0}, 1e-3).xi, 0.0);
}

TEST(WallSet, NumbersFloorsFirstAndKnowsWhatMoves) {
  WallSet w;
  FloorPlane f;
  f.split_radius = 0.05;
  f.omega_inner = 0.5;
  w.floors.push_back(f);
  AxialCylinder c;
  c.radius = 0.075;
  w.cylinders.push_back(c);
  ASSERT_EQ(w.count(), 2);
  const Vec3 x{0.0, 0.0745, 0.0005};
  EXPECT_EQ(w.touch(0, x, 1e-3).xi, f.touch(x, 1e-3).xi);
  EXPECT_EQ(w.touch(1, x, 1e-3).xi, c.touch(x, 1e-3).xi);
  EXPECT_TRUE(w.moves_at(0, {0.01, 0, 0}));
  EXPECT_FALSE(w.moves_at(0, {0.06, 0, 0}));
  EXPECT_FALSE(w.moves_at(1, {0, 0.075, 0}));
  w.cylinders[0].omega = 1;
  EXPECT_TRUE(w.moves_at(1, {0, 0.075, 0}));
}

}  // namespace
}  // namespace shz
