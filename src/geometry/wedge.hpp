#pragma once
// Rotational periodicity about the z axis: the domain is the sector
// 0 <= theta < alpha, and a particle leaving through one face re-enters through
// the other rotated by -/+alpha. Positions, velocities, angular velocities and
// tangential contact histories all rotate with it.
#include <cmath>

#include "core/constants.hpp"
#include "core/vec3.hpp"

namespace shz {

struct Wedge {
  double angle = 2 * kPi;  // alpha [rad]; 2 pi = no periodicity
  bool periodic() const { return angle < 2 * kPi * (1 - 1e-12); }
  // Rotation by k * alpha.
  RotZ rotation(int k) const { return k == 0 ? RotZ{} : RotZ::angle(k * angle); }
  // Number k of alpha-rotations that bring x into [0, alpha): +1 just below
  // theta = 0, -1 just past alpha (theta measured in (-pi, pi], so the answer
  // stays small for particles that moved less than a sector).
  int wrap_count(const Vec3& x) const {
    if (!periodic()) return 0;
    const double th = std::atan2(x.y, x.x);
    return -static_cast<int>(std::floor(th / angle));
  }
  // Smallest radius at which a sphere pair cut-off `cutoff` cannot see a
  // particle and its own image, nor two images of one partner: the chord
  // 2 r sin(alpha/2) must exceed 2 cutoff.
  double min_safe_radius(double cutoff) const {
    if (!periodic()) return 0.0;
    return cutoff / std::sin(0.5 * angle);
  }
};

}  // namespace shz
