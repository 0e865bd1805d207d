#pragma once
// Who owns what when one cell runs on several ranks (docs/mpi.md, "What is
// decomposed"): the wedge (or the full circle) cut into radial bands, each
// band into angular sectors, one rank per region. Band edges and sector
// cuts are chosen so that every rank owns about as many particles
// (balanced()), and move only when the counts drift (rebalanced()); with
// one band these are angular sectors, the cell's natural cut (it is
// axisymmetric), and the wedge's periodic faces make a band's first and
// last sectors neighbours, as its images do for one process. Pure functions
// of positions: every rank given the same positions computes the same
// regions bit for bit, and any particle's owner and ghost ranks alike.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/constants.hpp"
#include "core/vec3.hpp"
#include "geometry/wedge.hpp"

namespace shz::parallel {

// Rebalance when the largest rank's count exceeds the mean by this factor
// (docs/mpi.md, "What is decomposed"): a rebalance costs an all-gather of
// the positions and a larger migration, so small drifts are let be.
inline constexpr double kRebalanceAt = 1.05;
// The thinnest region accepted, in particle diameters: thinner, most of a
// rank's particles would be ghosts of another.
inline constexpr double kMinRegionDiameters = 3.0;

class RankRegions {
 public:
  RankRegions() = default;
  // Equal-angle sectors, one band (the layout before any particle is seen).
  static RankRegions sectors(const Wedge& wedge, int ranks);
  // Balanced by count on the positions x (every particle once, any order):
  // pure angular sectors when they are at least kMinRegionDiameters
  // diameters wide, else the band layout (bands x sectors, bands >= 2)
  // whose thinnest region is widest. Throws, with the largest rank count
  // that fits, when none fits.
  static RankRegions balanced(const Wedge& wedge, int ranks, const std::vector<Vec3>& x, double diameter);
  // The same layout (bands, sectors per band), edges and cuts balanced on x.
  RankRegions rebalanced(const std::vector<Vec3>& x) const;
  // `bands` bands (outer bands one sector more when bands does not divide
  // ranks), balanced on x; no fit check.
  static RankRegions layout(const Wedge& wedge, int ranks, int bands, const std::vector<Vec3>& x);

  int ranks() const { return ranks_; }
  int bands() const { return static_cast<int>(first_.size()) - 1; }
  int sectors_in(int band) const { return first_[band + 1] - first_[band]; }
  double period() const { return period_; }
  const std::vector<double>& edges() const { return edges_; }              // interior, ascending
  const std::vector<double>& cuts(int band) const { return cuts_[band]; }  // interior, ascending
  bool operator==(const RankRegions&) const = default;
  // "4 angular sectors" or "2 radial bands x 2 sectors" (logs, messages).
  std::string describe() const;

  // The angle of x in [0, period): a particle that crossed a face between
  // two rebuilds counts on the other side's sector, as its wrap will put it.
  double angle(const Vec3& x) const {
    double th = std::atan2(x.y, x.x);
    th -= period_ * std::floor(th / period_);
    return th >= period_ ? 0.0 : th;
  }
  int band(double rho) const {
    return static_cast<int>(std::upper_bound(edges_.begin(), edges_.end(), rho) - edges_.begin());
  }
  int owner(const Vec3& x) const {
    const int b = band(std::hypot(x.x, x.y));
    const auto& c = cuts_[b];
    return first_[b] + static_cast<int>(std::upper_bound(c.begin(), c.end(), angle(x)) - c.begin());
  }
  // Appends to out the ranks other than `self` whose region may come within
  // d of x (no repeats, ascending; a superset is correct, only dearer). A
  // region is a band rho in [e0, e1) and an angle range: its points are at
  // least |rho - rho_x| from x, and at least rho_x sin(delta) (rho_x past
  // pi/2) for an angle delta off x's; both bounds must be <= d.
  void near(const Vec3& x, double d, int self, std::vector<int>& out) const;

  // Per rank, how many of x it owns; and max / mean of such counts.
  std::vector<long> counts(const std::vector<Vec3>& x) const;
  static double imbalance(const std::vector<long>& counts);
  // The thinnest region's width on x: for each, the smaller of its arc at its
  // band's mean particle radius and (with several bands) the band's radial
  // width (the outer edges: the particles' extent, +- diameter / 2).
  double thinnest(const std::vector<Vec3>& x, double diameter) const;

 private:
  int ranks_ = 1;
  double period_ = 2 * kPi;                    // the wedge's angle (2 pi: the full cell)
  std::vector<double> edges_;                  // bands - 1 radial edges
  std::vector<int> first_{0, 1};               // per band its first rank, then ranks
  std::vector<std::vector<double>> cuts_{{}};  // per band, sectors - 1 angles
};

}  // namespace shz::parallel
