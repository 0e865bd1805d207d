#pragma once
// Segregation of the species (SPEC §7, paper §3): per species, the fraction of
// its mobile particles in concentric radial shells and in horizontal layers
// (number fractions, not densities: p(r) grows with r because the shells do,
// as in the paper's figure), and the mean r and z. Glued particles are part of
// the floor, not of the mixture, and are left out. z is measured from the
// floor (z = 0).
#include <string>
#include <vector>

#include "analysis/sample_view.hpp"

namespace shz {

struct SpeciesMeans {
  long count = 0;       // mobile particles of the species
  double mean_r = 0;    // [m]; NaN when count == 0
  double mean_z = 0;    // [m]
};

// Index = species. For the timeseries (mean r and z vs lambda).
std::vector<SpeciesMeans> species_means(const ParticleSample& p, int n_species = 2);

struct SegregationBins {
  double r_min = 0, r_max = 0.075;  // [m]
  double z_min = 0, z_max = 0.03;   // [m]
  int n_r = 30, n_z = 20;
};

struct Segregation {
  SegregationBins bins;
  std::vector<SpeciesMeans> species;
  // p_r[s][k]: fraction of species s in radial bin k (normalised by the
  // species' whole mobile count, so the bins sum to the fraction inside them,
  // 1 when they cover the cell). Same for p_z.
  std::vector<std::vector<double>> p_r, p_z;
};

Segregation segregation(const ParticleSample& p, const SegregationBins& bins, int n_species = 2);

// axis,lo[m],hi[m],center[m],p_A,p_B,... — the r bins, then the z bins.
std::string segregation_csv(const Segregation& s);

}  // namespace shz
