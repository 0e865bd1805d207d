#pragma once
// Random, well-mixed, non-overlapping insertion of the sample into the cell.
#include <vector>

#include "contact/material.hpp"
#include "core/rng.hpp"
#include "engine/particles.hpp"
#include "setup/sample.hpp"
#include "setup/shear_cell.hpp"

namespace shz {

struct InsertionResult {
  Particles particles;
  double column_height = 0;  // height of the insertion column [m]
};

// Particles are placed uniformly (by floor area) in a column whose height makes
// the loose volume fraction `packing`; sizes uniform in [(1-p) d, (1+p) d].
// The species order is shuffled first so the mixture is well mixed at every
// height. Deterministic for a given RNG state. Throws std::runtime_error if
// the column cannot be filled (packing too high).
InsertionResult insert_random(const ShearCell& cell, const std::vector<Species>& species, SampleCounts counts,
                              double packing, Rng& rng);

}  // namespace shz
