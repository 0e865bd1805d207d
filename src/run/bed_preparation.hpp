#pragma once
// The bed's preparation (SPEC §4) as steps, one sequence for every caller:
// `shearzone run` steps through it with outputs and checkpoints between the
// steps; `bench`, the Python Cell and bench_shear_cell call prepare_bed.
// Seeded insertion, damped settling checked at fixed step counts until
// KE/(m g d) is below the target, then the filling height, the floor layer
// glued (rough floor), damping off and the disk turning.
#include <functional>
#include <string>

#include "core/data_bundle.hpp"
#include "engine/engine.hpp"
#include "run/model.hpp"

namespace shz::run {

// Step 1: the sample inserted at random (seeded by sample.seed) into an
// engine that settles, damped. `column_height` receives the insertion
// column's height [m].
Engine start_settling(const Model& m, double* column_height = nullptr);

// Step 2, every settle_check_steps() steps.
long settle_check_steps(const Model& m);
struct SettleCheck {
  double measure = 0;      // KE/(m g d)
  bool settled = false;    // past prepare.settle_min_time and below the target
  bool timed_out = false;  // not settled by prepare.settle_max_time
};
SettleCheck check_settling(const Engine& e, const Model& m, double target);

// Step 3: the bed turned into a sheared one.
struct ShearStart {
  double filling_height = 0;  // [m], measured before gluing
  long glued_rotating = 0, glued_still = 0;
};
ShearStart start_shearing(Engine& e, const Model& m);

// The settled bed at the start of shearing, without a run directory.
struct PreparedBed {
  DataBundle state;            // Engine::save() at the start of shearing
  long particles = 0, glued_rotating = 0, glued_still = 0;
  long settle_steps = 0;
  double settle_time = 0;      // simulated [s]
  double settle_measure = 0;   // KE/(m g d) when settling stopped
  double settle_seconds = 0;   // wall clock [s]
  double filling_height = 0;   // [m]
  // io::source_version() of the build that prepared it ("unrecorded" for a
  // bed file written before this was recorded)
  std::string prepared_by;
};

// The three steps in a row. `settle_energy` <= 0 uses the config's
// prepare.settle_energy. `progress` (may be empty) is called after every
// settling check with the simulated time and the current KE/(m g d). Throws
// std::runtime_error if settling does not end by prepare.settle_max_time.
PreparedBed prepare_bed(const Model& m, double settle_energy = 0,
                        const std::function<void(double t, double measure)>& progress = {});

// The bundle's entries for the bed's preparation figures ("bed/..."), and back.
void store_bed_info(DataBundle& b, const PreparedBed& p);
PreparedBed load_bed_info(const DataBundle& b);

}  // namespace shz::run
