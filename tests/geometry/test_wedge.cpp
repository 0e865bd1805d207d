// The periodic wedge (geometry/wedge.hpp): rotations by whole wedge angles,
// the turns that bring a point back into the sector, and the radius from
// which a cut-off sphere cannot see a particle and its own image.
#include <gtest/gtest.h>

#include <cmath>

#include "core/constants.hpp"
#include "geometry/wedge.hpp"

namespace shz {
namespace {

TEST(Wedge, FullCircleIsNotPeriodic) {
  const Wedge full;
  EXPECT_FALSE(full.periodic());
  EXPECT_EQ(full.wrap_count({-1, -1e-3, 0}), 0);
  EXPECT_EQ(full.min_safe_radius(1e-3), 0.0);
  Wedge w;
  w.angle = kPi / 6;
  EXPECT_TRUE(w.periodic());
}

TEST(Wedge, WrapCountTurnsAPointBackIntoTheSector) {
  Wedge w;
  w.angle = kPi / 6;  // 30 degrees
  for (const double deg : {-95.0, -40.0, -1.0, 0.0, 15.0, 29.0, 31.0, 75.0, 170.0}) {
    const double th = deg * kPi / 180;
    const Vec3 x{0.05 * std::cos(th), 0.05 * std::sin(th), 0.01};
    const int k = w.wrap_count(x);
    // k = -floor(theta / alpha): the number of turns, whole sectors only.
    EXPECT_EQ(k, -static_cast<int>(std::floor(deg / 30.0))) << deg;
    const Vec3 y = w.rotation(k)(x);
    const double back = std::atan2(y.y, y.x);
    EXPECT_GE(back, -1e-12) << deg;
    EXPECT_LT(back, w.angle + 1e-12) << deg;
    EXPECT_NEAR(std::hypot(y.x, y.y), 0.05, 1e-15);
    EXPECT_EQ(y.z, x.z);
  }
}

TEST(Wedge, RotationsComposeAndInvert) {
  Wedge w;
  w.angle = kPi / 6;
  const Vec3 x{0.03, 0.01, 0.2};
  const Vec3 twice = w.rotation(1)(w.rotation(1)(x));
  const Vec3 once = w.rotation(2)(x);
  EXPECT_NEAR(twice.x, once.x, 1e-16);
  EXPECT_NEAR(twice.y, once.y, 1e-16);
  const Vec3 back = w.rotation(1).inverse()(w.rotation(1)(x));
  EXPECT_NEAR(back.x, x.x, 1e-17);
  EXPECT_NEAR(back.y, x.y, 1e-17);
  EXPECT_EQ(w.rotation(0)(x), x);  // exactly: no cos/sin of zero involved
}

// At the safe radius the chord between a point and its image, 2 r
// sin(alpha / 2), is twice the cut-off: nearer the axis they could both be
// within one cut-off sphere.
TEST(Wedge, SafeRadiusIsWhereTheChordIsTwoCutoffs) {
  Wedge w;
  w.angle = kPi / 6;
  const double cutoff = 2.5e-3, r = w.min_safe_radius(cutoff);
  const Vec3 x{r, 0, 0}, image = w.rotation(1)(x);
  EXPECT_NEAR(norm(image - x), 2 * cutoff, 1e-15);
}

}  // namespace
}  // namespace shz
