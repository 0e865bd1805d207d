#pragma once
#include <cstdint>
#include <string>

namespace shz {

// Which material case of SPEC §5 (paper Table 3) modifies the species.
enum class MaterialCase { Real, ESoftMuReal, EHardMuReal, ERealMuSoft, ERealMuHard };

struct SampleParams {
  double X = 0.0;              // N_B / (N_A + N_B)
  std::uint64_t seed = 1;
  MaterialCase material_case = MaterialCase::Real;
  long count_A = -1;           // explicit counts override the Table 1 / volume rule
  long count_B = -1;
};

struct PrepareParams {
  double insert_packing = 0.30;     // volume fraction of the random insertion column
  double settle_energy = 1e-6;      // stop settling when KE per particle / (m g d) < this (v_rms ~ 1 % of omega_o R_s)
  double settle_max_time = 10.0;    // [s] hard limit for settling (error if reached)
  double settle_min_time = 0.2;     // [s] never stop before this
  double glue_gap = 0.05;           // glue particles with z - R < glue_gap * d (floor layer)
};

}  // namespace shz
