#include "run/calibration.hpp"

#include <cmath>

#include "core/rng.hpp"
#include "io/process_clock.hpp"

namespace shz::run {

Calibration calibrate(const Model& m, long max_particles, long steps) {
  Particles p;
  const long n_target = std::min<long>(max_particles, m.counts.total());
  const double fB = m.counts.total() > 0 ? static_cast<double>(m.counts.B) / m.counts.total() : 0.0;
  double d_max = 0;
  for (const Species& s : m.species) d_max = std::max(d_max, s.diameter * (1 + s.polydispersity));
  const double a = 1.001 * m.d_mean;  // touching lattice: gravity loads the contacts gently
  Rng rng(12345);
  long k = 0;
  const double ro = m.cell.params.outer_radius;
  for (int iz = 0; k < n_target && iz < 1000; ++iz)
    for (double x = -ro; x < ro && k < n_target; x += a)
      for (double y = -ro; y < ro && k < n_target; y += a) {
        const Vec3 pos{x, y, d_max + iz * a};
        if (!m.cell.contains(pos, d_max) || m.cell.wedge.wrap_count(pos) != 0) continue;
        const int sp = rng.uniform() < fB ? 1 : 0;
        const Species& s = m.species[sp];
        p.add(k++, sp, 0.5 * m.d_mean, s.density, pos);
      }
  Engine e(std::move(p), m.cell.walls(), m.cell.wedge, m.table, m.engine_config());
  e.run(10);
  const double t0 = io::wall_seconds_now();
  e.run(steps);
  const double sec = io::wall_seconds_now() - t0;
  Calibration c;
  c.particles = static_cast<long>(e.particles().size());
  c.steps_per_rebuild = static_cast<double>(e.steps()) / std::max(1L, e.rebuilds());
  c.particle_steps_per_second = sec > 0 ? static_cast<double>(c.particles) * steps / sec : 0.0;
  c.bytes_per_particle = c.particles > 0 ? static_cast<double>(e.memory_bytes()) / c.particles : 0.0;
  return c;
}

}  // namespace shz::run
