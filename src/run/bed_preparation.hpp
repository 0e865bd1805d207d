#pragma once
// The settled bed at the start of shearing, without a run directory: what
// `shearzone bench` and bench_shear_cell time. The same steps as the run
// driver's preparation (SPEC §4): seeded insertion, damped settling to
// prepare.settle_energy, gluing of the floor layer (rough floor), damping off,
// disk turning.
#include <functional>
#include <string>

#include "run/model.hpp"
#include "core/data_bundle.hpp"

namespace shz::run {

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

// `settle_energy` <= 0 uses the config's prepare.settle_energy. `progress`
// (may be empty) is called after every settling check with the simulated time
// and the current KE/(m g d). Throws std::runtime_error if settling does not
// end by prepare.settle_max_time.
PreparedBed prepare_bed(const Model& m, double settle_energy = 0,
                        const std::function<void(double t, double measure)>& progress = {});

// The bundle's entries for the bed's preparation figures ("bed/..."), and back.
void store_bed_info(DataBundle& b, const PreparedBed& p);
PreparedBed load_bed_info(const DataBundle& b);

}  // namespace shz::run
