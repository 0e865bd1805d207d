#pragma once
// Velocity Verlet for one free particle, h = dt / 2: a step opens with the
// half kick v += h F/m, w += h T/I and the drift x += dt v, and closes, after
// the new forces, with the second half kick. Within Engine::run the particle
// loop closes one step and opens the next on the same forces: the same half
// kick twice, then the drift. (Glued particles move rigidly instead.)
#include "core/vec3.hpp"

namespace shz::verlet {

struct HalfKick {
  Vec3 dv, dw;
};
inline HalfKick half_kick(double h, double inv_mass, double inv_inertia, const Vec3& f, const Vec3& t) {
  return {(h * inv_mass) * f, (h * inv_inertia) * t};
}

struct FreeParticle {
  Vec3 x, v, w;
};
inline void kick(FreeParticle& s, const HalfKick& k) {
  s.v = s.v + k.dv;
  s.w = s.w + k.dw;
}
// The first half of a step: kick, then drift.
inline void open_step(FreeParticle& s, const HalfKick& k, double dt) {
  kick(s, k);
  s.x = s.x + dt * s.v;
}

}  // namespace shz::verlet
