#include "engine/diagnostics.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace shz {

namespace {
constexpr std::uint8_t kFree = static_cast<std::uint8_t>(Motion::Free);
template <class V>
std::size_t bytes_of(const V& v) {
  return v.capacity() * sizeof(typename V::value_type);
}
}  // namespace

EngineStats state_stats(const EngineState& s, const WallSet& walls) {
  const Particles& p = s.p;
  const PairList& pl = s.pairs;
  EngineStats st;
  for (std::size_t i = 0; i < p.size(); ++i) {
    st.disk_torque += s.disk_torque.empty() ? 0.0 : s.disk_torque[i];
    if (p.motion[i] != kFree) continue;
    ++st.free_particles;
    st.kinetic_energy += 0.5 * p.mass[i] * norm2(p.v[i]) + 0.5 * norm2(p.w[i]) / p.inv_inertia[i];
    for (int wi = 0; wi < walls.count(); ++wi) {
      const WallTouch wt = walls.touch(wi, p.x[i], p.radius[i]);
      if (wt.xi > 0) {
        ++st.contacts;
        st.max_overlap_over_d = std::max(st.max_overlap_over_d, wt.xi / (2 * p.radius[i]));
      }
    }
  }
  for (std::size_t q = 0; q < pl.size(); ++q) {
    if (pl.overlap[q] <= 0) continue;
    ++st.contacts;
    const double d = 2 * std::min(p.radius[pl.a[q]], p.radius[pl.b[q]]);
    st.max_overlap_over_d = std::max(st.max_overlap_over_d, pl.overlap[q] / d);
  }
  return st;
}

HealthReport state_health(const EngineState& s, double max_overlap_over_d, double escape_radius, double escape_z) {
  const Particles& p = s.p;
  const PairList& pl = s.pairs;
  HealthReport h;
  auto fail = [&](std::size_t i, const std::string& what) {
    std::ostringstream os;
    os.precision(6);
    os << what << " for particle id " << p.id[i] << " at t = " << s.time << " s (step " << s.steps << "), position ("
       << p.x[i].x << ", " << p.x[i].y << ", " << p.x[i].z << ") m";
    h.ok = false;
    h.message = os.str();
    h.particle_id = p.id[i];
  };
  for (std::size_t i = 0; i < p.size() && h.ok; ++i) {
    const Vec3 &x = p.x[i], &v = p.v[i], &w = p.w[i];
    if (!std::isfinite(x.x + x.y + x.z + v.x + v.y + v.z + w.x + w.y + w.z)) {
      fail(i, "non-finite position/velocity (likely cause: time step too large for the stiffness)");
    } else if (p.motion[i] == kFree &&
               (x.x * x.x + x.y * x.y > escape_radius * escape_radius || x.z < -escape_z * 0.1 || x.z > escape_z)) {
      fail(i, "particle escaped the cell (likely cause: time step too large, or overlapping insertion)");
    }
  }
  for (std::size_t q = 0; q < pl.size() && h.ok; ++q) {
    const int a = pl.a[q], b = pl.b[q];
    const double d = 2 * std::min(p.radius[a], p.radius[b]);
    if (pl.overlap[q] > max_overlap_over_d * d) {
      std::ostringstream os;
      os << "overlap " << pl.overlap[q] / d << " d between particles " << p.id[a] << " and " << p.id[b]
         << " exceeds the limit " << max_overlap_over_d
         << " d (likely cause: time step too large or particles too soft for the load)";
      fail(a, os.str());
    }
  }
  return h;
}

std::size_t state_bytes(const EngineState& s) {
  const Particles& p = s.p;
  const PairList& pl = s.pairs;
  std::size_t b = bytes_of(p.id) + bytes_of(p.species) + bytes_of(p.motion) + bytes_of(p.radius) + bytes_of(p.mass) +
                  bytes_of(p.inv_mass) + bytes_of(p.inv_inertia) + bytes_of(p.x) + bytes_of(p.v) + bytes_of(p.w) +
                  bytes_of(p.f) + bytes_of(p.t) + bytes_of(s.x_ref) + bytes_of(s.disk_torque);
  for (const auto& h : p.wall_history) b += bytes_of(h);
  for (const auto& h : s.wall_force) b += bytes_of(h);
  b += bytes_of(pl.a) + bytes_of(pl.b) + bytes_of(pl.image) + bytes_of(pl.history) + bytes_of(pl.force) +
       bytes_of(pl.nxf) + bytes_of(pl.overlap);
  return b;
}

}  // namespace shz
