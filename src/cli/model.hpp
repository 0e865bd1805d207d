#pragma once
// Everything a run derives from its configuration before any particle exists:
// species after the material case, counts, the cell, pair parameters, time step.
#include <vector>

#include "contact/pair_params.hpp"
#include "engine/engine.hpp"
#include "io/sim_config.hpp"
#include "setup/sample.hpp"
#include "setup/shear_cell.hpp"

namespace shz::cli {

struct Model {
  SimConfig config;
  std::vector<Species> species;   // after sample.case
  SampleCounts counts;
  ShearCell cell;
  PairTable table;
  double skin = 0;                // [m]
  double dt = 0;                  // [s]
  double rayleigh_A = 0, rayleigh_B = 0;  // [s]
  double d_mean = 0;              // number-weighted mean diameter of the sample [m]
  double omega = 0;
  // SIMD width of the engine's pair loop: the environment variable
  // SHZ_PAIR_KERNEL (auto, scalar, sse2, avx2, avx512; default auto), or
  // `shearzone bench --kernel`. Speed only: every kernel gives the same bits.
  PairKernel pair_kernel = PairKernel::Auto;

  EngineConfig engine_config() const;
  long shear_steps() const;       // steps from the start of shearing to lambda_end
  long steps_for_lambda(double lambda) const;
};

// Throws std::invalid_argument with a one-line reason for impossible input.
Model build_model(const SimConfig& c);

// The engine for the model's cell, wedge, pair table and time step, holding
// `p` (none: to restore a saved state into).
Engine make_engine(const Model& m, Particles p = {});

}  // namespace shz::cli
