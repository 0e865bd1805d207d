#include "run/bed_preparation.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/rng.hpp"
#include "engine/engine.hpp"
#include "io/process_clock.hpp"
#include "io/source_version.hpp"
#include "setup/insertion.hpp"
#include "setup/preparation.hpp"

namespace shz::run {

PreparedBed prepare_bed(const Model& m, double settle_energy,
                        const std::function<void(double, double)>& progress) {
  const SimConfig& cfg = m.config;
  const double target = settle_energy > 0 ? settle_energy : cfg.prepare.settle_energy;
  PreparedBed p;
  Rng rng(cfg.sample.seed);
  InsertionResult ins = insert_random(m.cell, m.species, m.counts, cfg.prepare.insert_packing, rng);
  Engine e = make_engine(m, std::move(ins.particles));
  e.set_damping(settling_damping_rate(cfg.cell.gravity, kSettleTerminalSpeed));
  const long n_check = std::max(1L, std::lround(kSettleCheckInterval / m.dt));
  const double t0 = io::wall_seconds_now();
  for (;;) {
    e.run(n_check);
    p.settle_measure = settling_measure(e, cfg.cell.gravity);
    if (progress) progress(e.time(), p.settle_measure);
    if (e.time() >= cfg.prepare.settle_min_time && p.settle_measure < target) break;
    if (e.time() >= cfg.prepare.settle_max_time) {
      std::ostringstream os;
      os << "settling did not reach KE/(m g d) < " << target << " within prepare.settle_max_time = "
         << cfg.prepare.settle_max_time << " s (reached " << p.settle_measure << ")";
      throw std::runtime_error(os.str());
    }
  }
  p.settle_seconds = io::wall_seconds_now() - t0;
  p.settle_steps = e.steps();
  p.settle_time = e.time();
  p.filling_height = measure_filling_height(e.particles(), m.cell, m.d_mean);
  if (cfg.cell.floor == FloorType::Rough) {
    const GlueResult g = glue_floor_layer(e, m.cell, cfg.prepare.glue_gap);
    p.glued_rotating = g.rotating;
    p.glued_still = g.still;
  }
  e.set_damping(0.0);
  m.cell.set_disk_omega(e, m.omega);
  e.invalidate();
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
