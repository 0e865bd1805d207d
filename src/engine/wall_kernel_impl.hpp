#pragma once
// The wall kernel on W lanes (engine/wall_kernel.hpp). Included by the
// pair_kernel*.cpp files only, each compiled for its instruction set.
#include <algorithm>
#include <type_traits>

#include "contact/contact_law.hpp"
#include "engine/param_lanes.hpp"
#include "engine/particles.hpp"
#include "engine/wall_kernel.hpp"

namespace shz {
namespace wall_kernel_detail {

// Loads and stores of W lanes, for packs and for plain doubles (W = 1).
template <class T>
inline T gather1(const double* base, const std::int32_t* idx) {
  if constexpr (std::is_same_v<T, double>) return base[*idx];
  else return T::gather(base, T::load_index(idx));
}
template <class T>
inline TVec3<T> gather3(const Vec3* base, const std::int32_t* idx) {
  if constexpr (std::is_same_v<T, double>) {
    return base[*idx];
  } else {
    TVec3<T> u;
    T::gather_xyz(&base[0].x, idx, u.x, u.y, u.z);
    return u;
  }
}
template <class T>
inline void store_lanes(const T& v, double* p) {
  if constexpr (std::is_same_v<T, double>) *p = v;
  else v.store(p);
}

// The wall's overlap with spheres (centre x, radius R), lane by lane, as
// FloorPlane::touch and AxialCylinder::touch compute it (<= 0: apart; a
// centre on the axis does not touch a cylinder).
template <class T>
inline T wall_overlap(const WallSet& ws, int wall, const TVec3<T>& x, const T& R) {
  const int nf = static_cast<int>(ws.floors.size());
  if (wall < nf) return R - (x.z - T(ws.floors[wall].z0));
  const AxialCylinder& c = ws.cylinders[wall - nf];
  const T zero(0.0);
  const T r = sqrt_of(x.x * x.x + x.y * x.y);
  const T xi = c.contain_inside ? r + R - T(c.radius) : T(c.radius) + R - r;
  return select(r == zero, select(xi > zero, zero, xi), xi);
}

template <class T>
struct TouchLanes {
  T xi;
  TVec3<T> n, point, v_wall;
};
// The rest of touch() for touching lanes (meaningless for the others).
template <class T>
inline TouchLanes<T> wall_touch(const WallSet& ws, int wall, const TVec3<T>& x, const T& R) {
  const int nf = static_cast<int>(ws.floors.size());
  const T zero(0.0);
  TouchLanes<T> t;
  t.xi = wall_overlap(ws, wall, x, R);
  T om;
  if (wall < nf) {
    const FloorPlane& fl = ws.floors[wall];
    t.n = {zero, zero, T(1.0)};
    t.point = {x.x, x.y, T(fl.z0)};
    const T r2 = x.x * x.x + x.y * x.y;
    om = select(T(fl.split_radius * fl.split_radius) > r2, T(fl.omega_inner), T(fl.omega_outer));
  } else {
    const AxialCylinder& c = ws.cylinders[wall - nf];
    const T r = sqrt_of(x.x * x.x + x.y * x.y);
    const TVec3<T> er{x.x / r, x.y / r, zero};
    t.n = c.contain_inside ? -er : er;
    t.point = TVec3<T>{er.x * T(c.radius), er.y * T(c.radius), x.z};
    om = T(c.omega);
  }
  t.v_wall = {-om * t.point.y, om * t.point.x, zero};  // rigid_rotation_velocity
  return t;
}

template <int W, class T>
void wall_forces(const WallKernelArgs& g) {
  using C = WallContacts;
  C& o = *g.out;
  const WallSet& ws = *g.walls;
  // Which particles touch: W at a time, listed in particle order.
  const long need = (g.p1 - g.p0) + 2 * C::kPad;
  if (static_cast<long>(o.particle.size()) < need) o.particle.resize(need);
  std::int32_t* list = o.particle.data();
  long n = 0, i = g.p0;
  if constexpr (W > 1) {
    const T zero(0.0);
    alignas(64) static constexpr std::int32_t kLanes[8] = {0, 1, 2, 3, 4, 5, 6, 7};
    const typename T::Index lanes = T::load_index(kLanes);
    for (; i + W <= g.p1; i += W) {
      TVec3<T> x;
      T::load_xyz(&g.x[i].x, x.x, x.y, x.z);
      const T R = T::load(g.radius + i);
      // Motion::Free is 0, the glued kinds are positive.
      const T glued = T::from_bytes(reinterpret_cast<const std::int8_t*>(g.motion + i));
      const unsigned hit = T::greater_bits(wall_overlap(ws, g.wall, x, R), zero) & ~T::greater_bits(glued, zero) &
                           ((1u << W) - 1u);
      T::compress_store(list + n, hit, lanes + static_cast<std::int32_t>(i));
      n += __builtin_popcount(hit);
    }
  }
  for (; i < g.p1; ++i) {
    if (g.motion[i] != static_cast<std::uint8_t>(Motion::Free)) continue;
    if (wall_overlap<double>(ws, g.wall, g.x[i], g.radius[i]) > 0) list[n++] = static_cast<std::int32_t>(i);
  }
  o.n = n;
  if (n == 0) return;
  // Lanes past the last contact repeat it (their results are not read).
  const long padded = (n + W - 1) / W * W;
  for (long e = n; e < padded; ++e) list[e] = list[n - 1];
  for (auto& f : o.out)
    if (static_cast<long>(f.size()) < padded) f.resize(padded + padded / 4 + C::kPad);
  // The contact law on the listed ones, as wall_contact computes it.
  [[maybe_unused]] const auto params = [&] {
    if constexpr (std::is_same_v<T, double>) return 0;
    else return ParamLookup<W, T>(g.table, g.n_species);
  }();
  for (long e = 0; e < n; e += W) {
    const std::int32_t* idx = list + e;
    const TVec3<T> x = gather3<T>(g.x, idx);
    const T R = gather1<T>(g.radius, idx);
    const TouchLanes<T> wt = wall_touch(ws, g.wall, x, R);
    TContactKinematics<T> k;
    k.n = wt.n;
    k.xi = wt.xi;
    k.R_star = R;
    k.v_c = (gather3<T>(g.v, idx) - wt.v_wall) - cross(R * gather3<T>(g.w, idx), wt.n);
    const TVec3<T> h = gather3<T>(g.history, idx);
    TContactForce<T> c;
    if constexpr (std::is_same_v<T, double>) {
      c = contact_force(k, g.table[g.species[*idx]], h, g.dt);
    } else {
      const PairParamsLanes<T> pp =
          params.single() ? params.broadcast() : params(T::gather(g.species, T::load_index(idx)));
      c = contact_force(k, pp, h, g.dt);
    }
    const TVec3<T> torque = (-R) * cross(wt.n, c.f_t);
    auto out3 = [&](int f, const TVec3<T>& u) {
      store_lanes(u.x, o.out[f].data() + e);
      store_lanes(u.y, o.out[f + 1].data() + e);
      store_lanes(u.z, o.out[f + 2].data() + e);
    };
    out3(C::FX, c.force);
    out3(C::TX, torque);
    out3(C::HX, c.history);
    store_lanes(wt.point.x, o.out[C::PX].data() + e);
    store_lanes(wt.point.y, o.out[C::PY].data() + e);
  }
}

}  // namespace wall_kernel_detail
}  // namespace shz
