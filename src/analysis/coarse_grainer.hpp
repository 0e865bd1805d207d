#pragma once
// Accumulates the primary coarse-grained fields (SPEC §6) of a sequence of
// snapshots on an (r, z) grid and forms the time-averaged derived fields.
//
// Primary sums per node (summed over samples, divided by the sample count in
// finalize()): mass density, momentum density (r, theta, z), angular momentum
// density L_z and moment-of-inertia density I_z, momentum flux (symmetric, 6),
// contact stress (full 3x3, force component first), total and per-species
// volume fraction and per-species number density. All vectors and tensors are
// in the local (e_r, e_theta, e_z) basis of the point where they are deposited
// (a particle centre or a point of a branch vector). Compression positive.
//
// Every particle counts, glued ones included: they are material rotating with
// (or resting on) the floor and belong to the density and momentum near it.
// Contacts are taken as the engine reports them: once per pair, force on the
// body at `a`, branch a - b (wall contacts: from the contact point to the
// centre only).
//
// Reproducibility: each node's sum is formed in particle (contact) index
// order, sample after sample. Threads split the grid by rows, never a node's
// sum, so the result is bit-identical for any thread count.
#include <array>
#include <vector>

#include "analysis/analysis_params.hpp"
#include "analysis/cg_fields.hpp"
#include "analysis/cg_grid.hpp"
#include "analysis/kernel.hpp"
#include "analysis/sample_view.hpp"
#include "core/data_bundle.hpp"

namespace shz {

class CoarseGrainer {
 public:
  // n_species: species indices in the snapshots must lie in [0, n_species).
  CoarseGrainer(const AnalysisParams& params, const CgGrid& grid, int n_species = 2);

  void accumulate(const Snapshot& s);
  long samples() const { return samples_; }
  const AnalysisParams& params() const { return params_; }
  const CgGrid& grid() const { return grid_; }
  int species_count() const { return n_species_; }

  // Exact state (sums, sample count, settings) for checkpoints; from_bundle
  // restores it bit for bit.
  DataBundle to_bundle() const;
  static CoarseGrainer from_bundle(const DataBundle& b);

  // Averages and derived fields; see docs/analysis.md for every definition.
  CgFields finalize() const;

  // Points of the Gauss-Legendre rule used along a branch vector of this
  // length (exposed for tests and docs).
  int branch_quadrature_points(double length) const;

 private:
  void accumulate_particles(const ParticleSample& p);
  void accumulate_contacts_smooth(const ContactSample& c);
  void accumulate_contacts_bins(const ContactSample& c);
  std::size_t pc() const { return kSpeciesBase + 2 * static_cast<std::size_t>(n_species_); }

  // Particle channels, node-major in part_ (node * pc() + channel).
  enum : std::size_t { kMass, kPr, kPt, kPz, kLz, kIz, kFrr, kFrt, kFrz, kFtt, kFtz, kFzz, kVol, kSpeciesBase };
  static constexpr std::size_t kCc = 9;  // contact channels: C[a][b] = f_a l_b, node-major in cont_

  AnalysisParams params_;
  CgGrid grid_;
  GridAxes axes_;
  Kernel2D kernel_;
  int n_species_;
  long samples_ = 0;
  double lambda_first_, lambda_last_;
  std::vector<double> part_, cont_;
  std::vector<double> inv_ar_;  // 1 / (alpha r_k) per grid column: the axisymmetric weight's factor
  // Gauss-Legendre rules on [0, 1], index = number of points.
  std::vector<std::vector<std::array<double, 2>>> gl_;
};

}  // namespace shz
