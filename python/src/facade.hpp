#pragma once
// The C++ side of the Python package, kept apart from pybind11 so that it
// holds no Python types: what the bindings (module.cpp) may reach of the
// engine goes through here, and only through the public Model/Engine API
// (run::build_model, run::make_engine, run::prepare_bed, Engine::run,
// Engine::particles, ShearCell::set_disk_omega, run::run_simulation), so the
// engine can change behind it.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/engine.hpp"
#include "run/bed_preparation.hpp"
#include "run/model.hpp"

namespace shz::py {

// The config file (empty: the quick preset compiled into the binary) with
// `section.key=value` overrides, as `shearzone run CONFIG --set ...` reads it.
SimConfig load_config(const std::string& path, const std::vector<std::string>& sets);

// `shearzone run` in this process: returns its exit code (0 ok, 1 run
// failure, 130 interrupted); bad input throws std::invalid_argument.
int run_config(const std::string& path, const std::vector<std::string>& sets, const std::string& out,
               int threads, bool force, bool quiet);
// `shearzone resume DIR`.
int resume_run(const std::string& dir, const std::vector<std::string>& sets, int threads, bool quiet);

// `shearzone contact --json`, as its JSON text.
std::string contact_json(const std::string& path, const std::vector<std::string>& sets, const std::string& species,
                         double speed, double target_e);

// A shear cell ready to shear: the config's bed prepared as `shearzone run`
// prepares it (insert, settle, glue, damping off, disk turning at cell.omega),
// in an engine the caller steps.
class Cell {
 public:
  Cell(const SimConfig& config, int threads);

  // n engine steps (Engine::run); the disk's angle grows by omega dt per step.
  void run(long n);
  void set_disk_omega(double omega);
  double disk_omega() const { return omega_; }
  // The disk's angle since the start of shearing [rad]: λ = ω_o t at the
  // config's constant speed.
  double disk_angle() const { return angle_; }

  const run::Model& model() const { return m_; }
  const Engine& engine() const { return *e_; }
  Engine& engine_mut() { return *e_; }
  // The preparation's figures (its state is moved into the engine: empty).
  const run::PreparedBed& bed() const { return bed_; }
  long shear_steps_done() const { return e_->steps() - start_step_; }
  int threads() const { return threads_; }

  // Grows each time a run() moved one of the particle arrays or reordered
  // the particles (the engine re-sorts them by cell every so many rebuilds,
  // into new arrays, and its per-thread tail can reallocate them): views
  // taken before then no longer show the engine's particles.
  std::uint64_t layout_version() const { return layout_version_; }

 private:
  // The arrays' addresses; with ids_, the particle order.
  std::vector<const void*> layout() const;

  run::Model m_;
  std::unique_ptr<Engine> e_;
  run::PreparedBed bed_;
  double omega_ = 0;
  double angle_ = 0;
  long start_step_ = 0;
  int threads_ = 0;
  std::uint64_t layout_version_ = 0;
  std::vector<const void*> layout_;
  // The order as of the last layout check: a re-sort that happened to give
  // every array back an address it had before still changes it.
  std::vector<std::int64_t> ids_;
};

}  // namespace shz::py
