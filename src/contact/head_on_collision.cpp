#include "contact/head_on_collision.hpp"

#include <algorithm>
#include <stdexcept>

#include "contact/contact_law.hpp"
#include "contact/restitution_theory.hpp"
#include "core/constants.hpp"

namespace shz {

CollisionResult simulate_head_on(double R1, double m1, double R2, double m2, const PairParams& pp,
                                 double v_impact, double dt) {
  if (!(R1 > 0 && R2 > 0 && m1 > 0 && m2 > 0)) throw std::invalid_argument("simulate_head_on: bad sphere");
  if (!(v_impact > 0)) throw std::invalid_argument("simulate_head_on: impact speed must be > 0");
  const double m_eff = m1 * m2 / (m1 + m2);
  const double R_star = effective_radius(R1, R2);
  const double t_hertz = hertz_contact_time(m_eff, pp.E_star, R_star, v_impact);
  if (!(dt > 0)) dt = t_hertz / kHeadOnStepsPerContact;

  // Centre-of-mass frame, contact point at the origin. The initial gap is a
  // non-integer number of flight steps so that the touch falls inside a step
  // and the interpolation is exercised.
  const double gap = 2.37 * v_impact * dt;
  SphereState s1, s2;
  s1.R = R1;
  s2.R = R2;
  s1.x = {-R1 - 0.5 * gap, 0, 0};
  s2.x = {R2 + 0.5 * gap, 0, 0};
  s1.v = {v_impact * m2 / (m1 + m2), 0, 0};
  s2.v = {-v_impact * m1 / (m1 + m2), 0, 0};

  CollisionResult res;
  Vec3 history, a1, a2;  // no force at the start: the spheres are apart
  double xi_prev = R1 + R2 - norm(s1.x - s2.x);
  double t = 0, t_touch = -1;
  // Generous cap: the damped contact lasts a little longer than the elastic one.
  const long max_steps = static_cast<long>(50.0 * (t_hertz + gap / v_impact) / dt) + 100;

  for (long n = 0; n < max_steps; ++n) {
    // Velocity Verlet; the velocity-dependent force is evaluated with the
    // half-step velocity, as a DEM engine does (one force call per step).
    s1.x += dt * s1.v + (0.5 * dt * dt) * a1;
    s2.x += dt * s2.v + (0.5 * dt * dt) * a2;
    s1.v += (0.5 * dt) * a1;
    s2.v += (0.5 * dt) * a2;
    const PairContactResult c = sphere_contact(s1, s2, pp, history, dt);
    if (c.xi > 0) {
      history = c.c.history;
      a1 = c.c.force * (1.0 / m1);
      a2 = c.c.force * (-1.0 / m2);
    } else {
      history = Vec3{};  // contact opened: its history is erased (SPEC §2)
      a1 = a2 = Vec3{};
    }
    s1.v += (0.5 * dt) * a1;
    s2.v += (0.5 * dt) * a2;
    t += dt;
    ++res.steps;

    const double xi = c.xi;
    res.max_overlap = std::max(res.max_overlap, xi);
    if (t_touch < 0 && xi_prev <= 0 && xi > 0) t_touch = t - dt + dt * (-xi_prev) / (xi - xi_prev);
    if (t_touch >= 0 && xi_prev > 0 && xi <= 0) {
      const double t_sep = t - dt + dt * xi_prev / (xi_prev - xi);
      res.contact_time = t_sep - t_touch;
      // Apart and force-free: the velocities are the final ones.
      const double u_after = s1.v.x - s2.v.x;
      res.e = -u_after / v_impact;
      return res;
    }
    xi_prev = xi;
  }
  throw std::runtime_error("simulate_head_on: the spheres did not separate");
}

CollisionResult simulate_head_on_species(const Species& a, const Species& b, const PairParams& pp, double v,
                                         double dt) {
  auto mass = [](const Species& s) { return s.density * (kPi / 6.0) * s.diameter * s.diameter * s.diameter; };
  return simulate_head_on(0.5 * a.diameter, mass(a), 0.5 * b.diameter, mass(b), pp, v, dt);
}

}  // namespace shz
