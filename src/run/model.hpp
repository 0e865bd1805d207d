#pragma once
// Everything a run derives from its configuration before any particle exists:
// species after the material case, counts, the cell, pair parameters, time step.
#include <string>
#include <vector>

#include "contact/pair_params.hpp"
#include "engine/engine.hpp"
#include "io/sim_config.hpp"
#include "setup/sample.hpp"
#include "setup/shear_cell.hpp"

namespace shz::run {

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

// Two configs with the same fingerprint are the same model and give the same
// run bit for bit: the material case is folded into the species, the
// material of a species with no particles is left out, and keys that do not
// change the trajectory (threads, checkpoints) are ignored. E.g. X = 0 of
// `real`, `E_soft_mu_real` and `E_real_mu_soft` (all species A) share one.
std::string model_fingerprint(const SimConfig& c);

// Settling time [s] as `info` and a study's cost estimate it: the free fall
// of the insertion column at the damped terminal speed (0.1 m/s), at least
// prepare.settle_min_time. The real settling ends when the bed is still.
double estimate_settle_time(const Model& m);

// The engine for the model's cell, wedge, pair table and time step, holding
// `p` (none: to restore a saved state into).
Engine make_engine(const Model& m, Particles p = {});

}  // namespace shz::run
