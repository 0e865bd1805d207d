#pragma once
// The physics of one contact (SPEC §2): Hertz elasticity with the
// Brilliantov et al. viscous normal force, incremental Mindlin no-slip
// tangential spring with Parteli–Poeschel damping, Coulomb cap.
//
// Pure functions: kinematics + pair parameters + old history in, forces and new
// history out. No loops, no storage, no knowledge of neighbour lists or walls,
// so it can be unit-tested alone and called from a device kernel later.
#include <cmath>

#include "contact/pair_params.hpp"
#include "core/vec3.hpp"

namespace shz {

// Geometry and relative motion of one contact, seen from body i.
struct ContactKinematics {
  Vec3 n;          // unit normal from j to i
  double xi = 0;   // overlap (> 0 in contact)
  double R_star = 0;
  Vec3 v_c;        // velocity of i's contact point relative to j's
};

struct ContactForce {
  Vec3 force;      // total force on i (normal + tangential)
  Vec3 f_t;        // tangential part, for torques
  double f_n = 0;  // normal force magnitude (>= 0)
  Vec3 history;    // new elastic tangential force (stored per contact)
  bool sliding = false;
};

// State of a sphere as the contact law needs it.
struct SphereState {
  Vec3 x, v, w;    // position, velocity, angular velocity
  double R = 0;
};

// Rotate a stored tangential elastic force into the tangent plane of n,
// keeping its magnitude (Luding 2008 eq. 17): the contact may have rolled.
inline Vec3 project_history(const Vec3& h, const Vec3& n) {
  const double h2 = norm2(h);
  if (h2 == 0.0) return h;
  Vec3 p = h - dot(h, n) * n;
  const double p2 = norm2(p);
  if (p2 == 0.0) return Vec3{};
  return p * std::sqrt(h2 / p2);
}

inline ContactForce contact_force(const ContactKinematics& k, const PairParams& pp, const Vec3& history,
                                  double dt) {
  ContactForce out;
  const double sqrt_xi = std::sqrt(k.xi);
  const double sqrt_Rxi = std::sqrt(k.R_star * k.xi);
  const double rho = (4.0 / 3.0) * pp.E_star * std::sqrt(k.R_star);
  const double vn = dot(k.v_c, k.n);  // = -xi_dot
  const double xi_dot = -vn;
  const double fn = rho * k.xi * sqrt_xi + 1.5 * pp.A_n * rho * sqrt_xi * xi_dot;
  out.f_n = fn > 0.0 ? fn : 0.0;  // never attractive

  const Vec3 v_t = k.v_c - vn * k.n;
  Vec3 f_el = project_history(history, k.n);
  const double k_t = 8.0 * pp.G_star * sqrt_Rxi;
  f_el -= (k_t * dt) * v_t;
  Vec3 f_t = f_el - (pp.A_t * sqrt_Rxi) * v_t;
  const double cap = pp.mu * out.f_n;
  const double ft2 = norm2(f_t);
  if (ft2 > cap * cap) {
    // Sliding: Coulomb force along the trial direction; the spring is reset to
    // it so that the contact sticks again as soon as the drive relaxes.
    f_t = ft2 > 0.0 ? f_t * (cap / std::sqrt(ft2)) : Vec3{};
    f_el = f_t;
    out.sliding = true;
  }
  out.f_t = f_t;
  out.history = f_el;
  out.force = out.f_n * k.n + f_t;
  return out;
}

// Kinematics of a sphere–sphere contact; returns xi <= 0 when apart.
inline ContactKinematics sphere_kinematics(const SphereState& i, const SphereState& j) {
  ContactKinematics k;
  const Vec3 d = i.x - j.x;
  const double dist = norm(d);
  k.xi = i.R + j.R - dist;
  if (k.xi <= 0.0 || dist == 0.0) { k.xi = k.xi > 0.0 ? 0.0 : k.xi; return k; }
  k.n = d * (1.0 / dist);
  k.R_star = effective_radius(i.R, j.R);
  k.v_c = (i.v - j.v) - cross(i.R * i.w + j.R * j.w, k.n);
  return k;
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
