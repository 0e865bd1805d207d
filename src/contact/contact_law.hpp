#pragma once
// The physics of one contact (SPEC §2): Hertz elasticity with the
// Brilliantov et al. viscous normal force, incremental Mindlin no-slip
// tangential spring with Parteli–Poeschel damping, Coulomb cap.
//
// Pure functions: kinematics + pair parameters + old history in, forces and new
// history out. No loops, no storage, no knowledge of neighbour lists or walls,
// so it can be unit-tested alone and called from a device kernel later.
//
// The number type T is double, or a SIMD pack of W doubles (core/simd_pack.hpp)
// that evaluates W contacts at once (engine/pair_kernel_impl.hpp). The law is
// written without branches (select() picks per lane), so one source serves
// both and each lane of a pack gives the bits the double version gives.
#include <cmath>

#include "contact/pair_params.hpp"
#include "core/lane_math.hpp"
#include "core/vec3.hpp"

namespace shz {

// Geometry and relative motion of one contact, seen from body i.
template <class T>
struct TContactKinematics {
  TVec3<T> n;      // unit normal from j to i
  T xi{};          // overlap (> 0 in contact)
  T R_star{};
  TVec3<T> v_c;    // velocity of i's contact point relative to j's
};
using ContactKinematics = TContactKinematics<double>;

template <class T>
struct TContactForce {
  TVec3<T> force;    // total force on i (normal + tangential)
  TVec3<T> f_t;      // tangential part, for torques
  T f_n{};           // normal force magnitude (>= 0)
  TVec3<T> history;  // new elastic tangential force (stored per contact)
  decltype(T{} > T{}) sliding{};  // per lane: the Coulomb cap acted
};
using ContactForce = TContactForce<double>;

// State of a sphere as the contact law needs it.
struct SphereState {
  Vec3 x, v, w;    // position, velocity, angular velocity
  double R = 0;
};

// Rotate a stored tangential elastic force into the tangent plane of n,
// keeping its magnitude (Luding 2008 eq. 17): the contact may have rolled.
// A zero history stays as it is; one parallel to n has no tangential part.
template <class T>
inline TVec3<T> project_history(const TVec3<T>& h, const TVec3<T>& n) {
  const T h2 = norm2(h);
  const TVec3<T> p = h - dot(h, n) * n;
  const T p2 = norm2(p);
  const T zero(0.0);
  const TVec3<T> scaled = p * sqrt_of(h2 / p2);  // not used where p2 = 0 (0/0)
  return select(h2 == zero, h, select(p2 == zero, TVec3<T>{}, scaled));
}

// P: PairParams, or the same fields as packs (one pair per lane).
template <class T, class P>
inline TContactForce<T> contact_force(const TContactKinematics<T>& k, const P& pp, const TVec3<T>& history,
                                      double dt) {
  TContactForce<T> out;
  const T zero(0.0);
  const T sqrt_xi = sqrt_of(k.xi);
  const T sqrt_Rxi = sqrt_of(k.R_star * k.xi);
  const T rho = (4.0 / 3.0) * T(pp.E_star) * sqrt_of(k.R_star);
  const T vn = dot(k.v_c, k.n);  // = -xi_dot
  const T xi_dot = -vn;
  const T fn = rho * k.xi * sqrt_xi + T(1.5) * T(pp.A_n) * rho * sqrt_xi * xi_dot;
  out.f_n = select(fn > zero, fn, zero);  // never attractive

  const TVec3<T> v_t = k.v_c - vn * k.n;
  TVec3<T> f_el = project_history(history, k.n);
  const T k_t = T(8.0) * T(pp.G_star) * sqrt_Rxi;
  f_el -= (k_t * T(dt)) * v_t;
  const TVec3<T> f_t = f_el - (T(pp.A_t) * sqrt_Rxi) * v_t;
  const T cap = T(pp.mu) * out.f_n;
  const T ft2 = norm2(f_t);
  // Sliding: Coulomb force along the trial direction; the spring is reset to
  // it so that the contact sticks again as soon as the drive relaxes.
  out.sliding = ft2 > cap * cap;
  const TVec3<T> f_slide = select(ft2 > zero, f_t * (cap / sqrt_of(ft2)), TVec3<T>{});
  out.f_t = select(out.sliding, f_slide, f_t);
  out.history = select(out.sliding, f_slide, f_el);
  out.force = out.f_n * k.n + out.f_t;
  return out;
}

// Separation of two spheres: d = x_i - x_j, its length, and the overlap
// xi = R_i + R_j - |d| (> 0: touching; coincident centres count as apart).
template <class T>
struct TSeparation {
  TVec3<T> d;
  T dist{}, xi{};
};
template <class T>
inline TSeparation<T> separation(const TVec3<T>& xi, const TVec3<T>& xj, const T& Ri, const T& Rj) {
  TSeparation<T> s;
  s.d = xi - xj;
  s.dist = sqrt_of(norm2(s.d));
  const T zero(0.0);
  const T xi0 = Ri + Rj - s.dist;
  s.xi = select(s.dist == zero, select(xi0 > zero, zero, xi0), xi0);
  return s;
}

// Kinematics of a touching pair from its separation (meaningless when apart).
template <class T>
inline TContactKinematics<T> sphere_kinematics(const TSeparation<T>& s, const TVec3<T>& vi, const TVec3<T>& wi,
                                               const T& Ri, const TVec3<T>& vj, const TVec3<T>& wj, const T& Rj) {
  TContactKinematics<T> k;
  k.xi = s.xi;
  k.n = s.d * (T(1.0) / s.dist);
  k.R_star = effective_radius(Ri, Rj);
  k.v_c = (vi - vj) - cross(Ri * wi + Rj * wj, k.n);
  return k;
}

// Kinematics of a sphere–sphere contact; xi <= 0 (and the rest zero) when apart.
inline ContactKinematics sphere_kinematics(const SphereState& i, const SphereState& j) {
  const TSeparation<double> s = separation(i.x, j.x, i.R, j.R);
  if (s.xi <= 0.0) {
    ContactKinematics k;
    k.xi = s.xi;
    return k;
  }
  return sphere_kinematics(s, i.v, i.w, i.R, j.v, j.w, j.R);
}

struct PairContactResult {
  ContactForce c;
  Vec3 torque_i, torque_j;
  double xi = 0;  // <= 0: no contact (forces zero, history must be erased)
};

// Two particle states + pair parameters in; force on i, torques, new history out.
inline PairContactResult sphere_contact(const SphereState& i, const SphereState& j, const PairParams& pp,
                                        const Vec3& history, double dt) {
  PairContactResult r;
  const ContactKinematics k = sphere_kinematics(i, j);
  r.xi = k.xi;
  if (k.xi <= 0.0) return r;
  r.c = contact_force(k, pp, history, dt);
  const Vec3 nxf = cross(k.n, r.c.f_t);
  r.torque_i = (-i.R) * nxf;
  r.torque_j = (-j.R) * nxf;
  return r;
}

// A wall supplies the contact: normal into the particle, overlap and the wall's
// velocity at the contact point. R* = R_i (wall of infinite radius, SPEC §3).
struct WallContactResult {
  ContactForce c;
  Vec3 torque;
  double xi = 0;
};

inline WallContactResult wall_contact(const SphereState& i, const Vec3& n, double xi, const Vec3& v_wall,
                                      const PairParams& pp, const Vec3& history, double dt) {
  WallContactResult r;
  r.xi = xi;
  if (xi <= 0.0) return r;
  ContactKinematics k;
  k.n = n;
  k.xi = xi;
  k.R_star = i.R;
  k.v_c = (i.v - v_wall) - cross(i.R * i.w, n);
  r.c = contact_force(k, pp, history, dt);
  r.torque = (-i.R) * cross(n, r.c.f_t);
  return r;
}

}  // namespace shz
