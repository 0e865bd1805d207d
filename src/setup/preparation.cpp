#include "setup/preparation.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace shz {

double settling_damping_rate(double gravity, double terminal_speed) { return gravity / terminal_speed; }

double settling_measure(const Engine& e, double gravity) {
  const Particles& p = e.particles();
  double m = 0, d = 0;
  long n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.motion[i] != static_cast<std::uint8_t>(Motion::Free)) continue;
    m += p.mass[i];
    d += 2 * p.radius[i];
    ++n;
  }
  if (n == 0) return 0;
  const EngineStats s = e.stats();
  return (s.kinetic_energy / n) / ((m / n) * gravity * (d / n));
}

double measure_filling_height(const Particles& p, const ShearCell& cell, double d_mean) {
  const double h = 2 * d_mean;
  std::map<std::pair<long, long>, double> top;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const long a = static_cast<long>(std::floor(p.x[i].x / h)), b = static_cast<long>(std::floor(p.x[i].y / h));
    double& t = top[{a, b}];
    t = std::max(t, p.x[i].z + p.radius[i]);
  }
  double sum = 0;
  long n = 0;
  for (const auto& [k, t] : top) {
    // keep columns whose four corners are inside the domain
    bool inside = true;
    for (int c = 0; c < 4 && inside; ++c) {
      const Vec3 corner{(k.first + (c & 1)) * h, (k.second + (c >> 1)) * h, 1.0};
      inside = cell.contains(corner, 0.0) && cell.wedge.wrap_count(corner) == 0;
    }
    if (!inside) continue;
    sum += t;
    ++n;
  }
  return n > 0 ? sum / n : 0.0;
}

GlueResult glue_floor_layer(Engine& e, const ShearCell& cell, double gap_fraction) {
  GlueResult g;
  Particles& p = e.particles_mut();
  const double rs2 = cell.params.split_radius * cell.params.split_radius;
  double R_max = 0;
  for (double R : p.radius) R_max = std::max(R_max, R);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.motion[i] != static_cast<std::uint8_t>(Motion::Free)) continue;
    if (p.x[i].z - p.radius[i] >= gap_fraction * 2 * p.radius[i]) continue;
    const double r2 = p.x[i].x * p.x[i].x + p.x[i].y * p.x[i].y;
    // Near the split the layer stays free, in a band wide enough that the
    // closest rotating and still glued particles leave a radial gap of at
    // least the largest diameter. A narrower gap pinches a free particle
    // caught in it between two kinematically driven walls: with the rule
    // |r - R_s| < R (straddling particles only), 4 of the 35 laptop-study runs
    // stopped at overlaps of 0.35-0.42 d, soft A particles at z ~ 1.5 mm
    // squeezed between a rotating and a still glued particle, and the stored
    // energy ejected particles at up to 1 m/s (40x the disk's rim speed).
    const double r = std::sqrt(r2), R = p.radius[i];
    if (std::abs(r - cell.params.split_radius) < R + R_max) continue;
    const bool rot = r2 < rs2;
    p.motion[i] = static_cast<std::uint8_t>(rot ? Motion::GluedRotating : Motion::GluedStatic);
    p.v[i] = {};
    p.w[i] = {};
    for (auto& hw : p.wall_history) hw[i] = {};
    (rot ? g.rotating : g.still) += 1;
  }
  e.invalidate();
  return g;
}

}  // namespace shz
