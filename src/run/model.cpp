#include "run/model.hpp"

#include <cmath>
#include <algorithm>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "contact/restitution_theory.hpp"
#include "core/constants.hpp"
#include "io/config_loader.hpp"
#include "setup/materials.hpp"

namespace shz::run {

Model build_model(const SimConfig& c) {
  Model m;
  m.config = c;
  m.species = apply_material_case(c.species, c.sample.material_case);
  double d_max = 0;
  for (const Species& s : m.species) d_max = std::max(d_max, s.diameter * (1 + s.polydispersity));
  m.skin = c.run.skin * d_max;
  m.cell = make_shear_cell(c.cell, d_max + m.skin);
  m.counts = sample_counts(c.sample, m.species, m.cell.area_fraction());
  if (m.counts.total() <= 0) throw std::invalid_argument("sample: no particles (check sample.X and counts)");
  m.omega = c.cell.omega;
  m.table = build_pair_table(m.species, c.contact, c.walls, std::abs(c.cell.omega) * c.cell.split_radius);
  m.rayleigh_A = rayleigh_time(m.species[0]);
  m.rayleigh_B = rayleigh_time(m.species[1]);
  // The stiffest species present sets the time step.
  double tr = 1e300;
  if (m.counts.A > 0) tr = std::min(tr, m.rayleigh_A);
  if (m.counts.B > 0) tr = std::min(tr, m.rayleigh_B);
  m.dt = c.run.dt > 0 ? c.run.dt : c.run.dt_fraction * tr;
  m.d_mean = (m.counts.A * m.species[0].diameter + m.counts.B * m.species[1].diameter) / m.counts.total();
  if (c.cell.omega == 0) throw std::invalid_argument("cell.omega = 0: the disk must turn to shear the sample");
  if (const char* k = std::getenv("SHZ_PAIR_KERNEL"); k != nullptr && *k != '\0') {
    try {
      m.pair_kernel = parse_supported_pair_kernel(k);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("environment variable SHZ_PAIR_KERNEL: ") + e.what());
    }
  }
  return m;
}

std::string model_fingerprint(const SimConfig& c) {
  const Model m = build_model(c);
  SimConfig k = c;
  k.species = m.species;
  k.sample.material_case = MaterialCase::Real;
  if (m.counts.A == 0) k.species[0].material = Material{};
  if (m.counts.B == 0) k.species[1].material = Material{};
  const SimConfig d = io::default_sim_config();
  k.run.threads = d.run.threads;
  k.checkpoint = d.checkpoint;
  k.source.clear();
  return io::config_hash(k) + ":" + std::to_string(m.counts.A) + ":" + std::to_string(m.counts.B);
}

double estimate_settle_time(const Model& m) {
  double vol = 0;
  vol += static_cast<double>(m.counts.A) * kPi / 6 * std::pow(m.species[0].diameter, 3);
  vol += static_cast<double>(m.counts.B) * kPi / 6 * std::pow(m.species[1].diameter, 3);
  const double column = vol / (m.config.prepare.insert_packing * m.cell.floor_area());
  return std::max(m.config.prepare.settle_min_time, column / 0.1 + 0.1);
}

Engine make_engine(const Model& m, Particles p) {
  return Engine(std::move(p), m.cell.walls(), m.cell.wedge, m.table, m.engine_config());
}

EngineConfig Model::engine_config() const {
  EngineConfig e;
  e.dt = dt;
  e.skin = skin;
  e.gravity = {0, 0, -config.cell.gravity};
  e.kernel = pair_kernel;
  return e;
}

long Model::steps_for_lambda(double lambda) const {
  return std::lround(lambda / (std::abs(omega) * dt));
}

long Model::shear_steps() const { return steps_for_lambda(config.run.lambda_end); }

}  // namespace shz::run
