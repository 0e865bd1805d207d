#pragma once
// The local cylindrical basis (e_r, e_theta, e_z) at a point. On the axis
// (r = 0) the azimuth is undefined; e_r = x is taken so the result stays
// finite (nothing is deposited there by a smooth kernel anyway: r_node > 0).
#include <cmath>

#include "core/vec3.hpp"

namespace shz {

struct LocalBasis {
  double r, c, s;  // radius and cos/sin of the azimuth
  // sqrt rather than hypot: no overflow risk at cell scales, and hypot is
  // the costliest call of the stress accumulation.
  explicit LocalBasis(const Vec3& p) : r(std::sqrt(p.x * p.x + p.y * p.y)) {
    if (r > 0) { c = p.x / r; s = p.y / r; }
    else { c = 1; s = 0; }
  }
  // Components (r, theta, z) of a Cartesian vector, returned as (x, y, z).
  Vec3 to_local(const Vec3& v) const { return {c * v.x + s * v.y, -s * v.x + c * v.y, v.z}; }
};

}  // namespace shz
