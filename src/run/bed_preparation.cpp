#include "run/bed_preparation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/rng.hpp"
#include "io/process_clock.hpp"
#include "io/source_version.hpp"
#include "setup/insertion.hpp"
#include "setup/preparation.hpp"

namespace shz::run {

Engine start_settling(const Model& m, double* column_height) {
  Rng rng(m.config.sample.seed);
  InsertionResult ins = insert_random(m.cell, m.species, m.counts, m.config.prepare.insert_packing, rng);
  if (column_height) *column_height = ins.column_height;
  Engine e = make_engine(m, std::move(ins.particles));
  e.set_damping(settling_damping_rate(m.config.cell.gravity, kSettleTerminalSpeed));
  return e;
}

long settle_check_steps(const Model& m) { return std::max(1L, std::lround(kSettleCheckInterval / m.dt)); }

SettleCheck check_settling(const Engine& e, const Model& m, double target) {
  SettleCheck c;
  c.measure = settling_measure(e, m.config.cell.gravity);
  c.settled = e.time() >= m.config.prepare.settle_min_time && c.measure < target;
  c.timed_out = !c.settled && e.time() >= m.config.prepare.settle_max_time;
  return c;
}

ShearStart start_shearing(Engine& e, const Model& m) {
  ShearStart s;
  s.filling_height = measure_filling_height(e.particles(), m.cell, m.d_mean);
  if (m.config.cell.floor == FloorType::Rough) {
    const GlueResult g = glue_floor_layer(e, m.cell, m.config.prepare.glue_gap);
    s.glued_rotating = g.rotating;
    s.glued_still = g.still;
  }
  e.set_damping(0.0);
  m.cell.set_disk_omega(e, m.omega);
  e.invalidate();
  return s;
}

PreparedBed prepare_bed(const Model& m, double settle_energy,
                        const std::function<void(double, double)>& progress) {
  const SimConfig& cfg = m.config;
  const double target = settle_energy > 0 ? settle_energy : cfg.prepare.settle_energy;
  PreparedBed p;
  Engine e = start_settling(m);
  const long n_check = settle_check_steps(m);
  const double t0 = io::wall_seconds_now();
  for (;;) {
    e.run(n_check);
    const SettleCheck c = check_settling(e, m, target);
    p.settle_measure = c.measure;
    if (progress) progress(e.time(), c.measure);
    if (c.settled) break;
    if (c.timed_out) {
      std::ostringstream os;
      os << "settling did not reach KE/(m g d) < " << target << " within prepare.settle_max_time = "
         << cfg.prepare.settle_max_time << " s (reached " << c.measure << ")";
      throw std::runtime_error(os.str());
    }
  }
  p.settle_seconds = io::wall_seconds_now() - t0;
  p.settle_steps = e.steps();
  p.settle_time = e.time();
  const ShearStart s = start_shearing(e, m);
  p.filling_height = s.filling_height;
  p.glued_rotating = s.glued_rotating;
  p.glued_still = s.glued_still;
  p.particles = static_cast<long>(e.particles().size());
  p.state = e.save();
  p.prepared_by = io::source_version();
  return p;
}
void store_bed_info(DataBundle& b, const PreparedBed& p) {
  b.i64["bed/counts"] = {p.particles, p.glued_rotating, p.glued_still, p.settle_steps};
  b.f64["bed/values"] = {p.settle_time, p.settle_measure, p.settle_seconds, p.filling_height};
  b.attrs["bed/source_version"] = p.prepared_by;
}

PreparedBed load_bed_info(const DataBundle& b) {
  PreparedBed p;
  const auto& c = b.ints("bed/counts");
  const auto& v = b.doubles("bed/values");
  if (c.size() != 4 || v.size() != 4) throw std::runtime_error("bed info: wrong sizes");
  p.particles = c[0];
  p.glued_rotating = c[1];
  p.glued_still = c[2];
  p.settle_steps = c[3];
  p.settle_time = v[0];
  p.settle_measure = v[1];
  p.settle_seconds = v[2];
  p.filling_height = v[3];
  const auto src = b.attrs.find("bed/source_version");
  p.prepared_by = src == b.attrs.end() ? io::kUnrecordedSource : src->second;
  return p;
}

}  // namespace shz::run
