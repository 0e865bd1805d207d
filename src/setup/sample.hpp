#pragma once
// Sample composition (SPEC §4–5): material cases, particle counts.
#include <vector>

#include "contact/material.hpp"
#include "setup/sample_params.hpp"

namespace shz {

struct SampleCounts {
  long A = 0, B = 0;
  long total() const { return A + B; }
};

// Paper Table 1 (full cell, R_o = 75 mm): N_A, N_B for the paper's X values.
inline constexpr double kTable1X[] = {0.0, 0.05, 0.25, 0.50, 0.75, 0.85, 1.0};
inline constexpr long kTable1A[] = {26975, 24675, 17104, 9757, 4244, 2497, 0};
inline constexpr long kTable1B[] = {0, 1361, 5695, 9917, 13160, 14133, 15465};
inline constexpr double kPaperOuterRadius = 0.075;  // floor area the Table 1 counts fill

// Volume-substitution rule of paper §2.1: (N0 - N_A) d_A^3 = N_B d_B^3 with
// X = N_B / (N_A + N_B); returns real-valued counts (not rounded).
void volume_rule_counts(double X, double N0, double dA, double dB, double& NA, double& NB);

// Counts for the run: Table 1 when X is one of the paper's values (within 1e-9),
// the volume rule otherwise, scaled by `area_fraction` (the domain's floor area
// over the paper's full floor, pi 75 mm^2) and rounded; explicit counts in the
// params win.
SampleCounts sample_counts(const SampleParams& p, const std::vector<Species>& species, double area_fraction);

// Species after applying the material case of SPEC §5 (paper Table 3).
std::vector<Species> apply_material_case(std::vector<Species> species, MaterialCase c);

const char* material_case_name(MaterialCase c);

}  // namespace shz
