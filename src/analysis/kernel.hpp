#pragma once
// Coarse-graining kernels in the (r, z) half-plane (SPEC §6, docs/analysis.md).
//
// Every kernel is a 2-D density phi_2D(dr, dz) with unit integral over the
// plane; the axisymmetric weight of a particle at (r_i, z_i) seen from a field
// point (r, z) of a cell of opening angle alpha is
//     phi_RZ = phi_2D(r - r_i, z - z_i) / (alpha r),
// whose volume integral over the wedge is again 1 (dV = alpha r dr dz). The
// normalisations below are analytic, so the fields do not depend on the grid
// that samples them.
#include <cmath>
#include <stdexcept>
#include <string>

#include "analysis/analysis_params.hpp"
#include "core/constants.hpp"

namespace shz {

// Gaussian with standard deviation w per axis, cut at s = 3w and renormalised
// over the truncated disc: int_0^c 2 pi s exp(-s^2/2w^2) ds = 2 pi w^2 (1 - e^{-c^2/2w^2}).
// The cut loses 1.1 % of the untruncated mass; renormalising keeps every
// particle's mass exactly instead of biasing the density low by that much.
struct GaussKernel2D {
  double w, c, inv_2w2, norm;
  explicit GaussKernel2D(double width)
      : w(width), c(3 * width), inv_2w2(1 / (2 * width * width)),
        norm(1 / (2 * kPi * width * width * (1 - std::exp(-4.5)))) {}
  double cutoff() const { return c; }
  double operator()(double dr, double dz) const { return of_s2(dr * dr + dz * dz); }
  double of_s2(double s2) const { return s2 < c * c ? norm * std::exp(-s2 * inv_2w2) : 0.0; }
  // Variance per axis of the truncated Gaussian: w^2 (1 - (1 + X) e^-X) / (1 - e^-X), X = 4.5.
  double axis_std() const { return w * std::sqrt((1 - 5.5 * std::exp(-4.5)) / (1 - std::exp(-4.5))); }
};

// Lucy (1977) polynomial with support radius c = 3w, i.e. the same support as
// the Gaussian of the same width, so that switching kernel keeps the
// resolution (axis std 0.299 c = 0.896 w vs 0.974 w for the Gaussian).
// phi = 5/(pi c^2) (1 + 3q)(1 - q)^3, q = s/c: int_0^1 q (1+3q)(1-q)^3 dq = 1/10.
// It is C^2 at the cutoff, so quadrature along branch vectors converges fast.
struct LucyKernel2D {
  double c, inv_c, norm;
  explicit LucyKernel2D(double width) : c(3 * width), inv_c(1 / (3 * width)), norm(5 / (kPi * c * c)) {}
  double cutoff() const { return c; }
  double operator()(double dr, double dz) const { return of_s2(dr * dr + dz * dz); }
  double of_s2(double s2) const {
    if (s2 >= c * c) return 0.0;
    const double q = std::sqrt(s2) * inv_c, m = 1 - q;
    return norm * (1 + 3 * q) * m * m * m;
  }
  // <s^2> = 2 pi norm c^4 int q^3 (1+3q)(1-q)^3 dq = 5 c^2 / 28; per axis half of it.
  double axis_std() const { return c * std::sqrt(5.0 / 56.0); }
};

// Plain toroidal bins of the grid: phi_2D = 1/h^2 if the particle lies in the
// node's own cell, else 0. Binning rather than a box centred on the particle,
// so each particle's whole mass lands in one node and the bin volume is exactly
// alpha (r_hi^2 - r_lo^2)/2 h = alpha r_node h^2. analysis.width is not used.
struct HeavisideBins2D {
  double h;
  explicit HeavisideBins2D(double spacing) : h(spacing) {}
  double cutoff() const { return 0.5 * h; }
  double weight() const { return 1 / (h * h); }
  double axis_std() const { return h / std::sqrt(12.0); }
};

// Runtime choice among the three, used by the coarse grainer. The smooth
// kernels go through of_s2 (one switch per evaluation, well predicted).
class Kernel2D {
 public:
  Kernel2D(KernelType type, double width, double grid)
      : type_(type), gauss_(width > 0 ? width : 1), lucy_(width > 0 ? width : 1), bins_(grid) {
    if (type != KernelType::Heaviside && !(width > 0)) throw std::invalid_argument("analysis.width must be > 0");
    if (!(grid > 0)) throw std::invalid_argument("analysis.grid must be > 0");
  }
  KernelType type() const { return type_; }
  bool smooth() const { return type_ != KernelType::Heaviside; }
  double cutoff() const {
    return type_ == KernelType::Gauss ? gauss_.cutoff() : type_ == KernelType::Lucy ? lucy_.cutoff() : bins_.cutoff();
  }
  double axis_std() const {
    return type_ == KernelType::Gauss ? gauss_.axis_std() : type_ == KernelType::Lucy ? lucy_.axis_std() : bins_.axis_std();
  }
  // Smooth kernels only.
  double of_s2(double s2) const { return type_ == KernelType::Gauss ? gauss_.of_s2(s2) : lucy_.of_s2(s2); }
  double operator()(double dr, double dz) const { return of_s2(dr * dr + dz * dz); }
  const HeavisideBins2D& bins() const { return bins_; }

 private:
  KernelType type_;
  GaussKernel2D gauss_;
  LucyKernel2D lucy_;
  HeavisideBins2D bins_;
};

inline std::string kernel_name(KernelType t) {
  return t == KernelType::Gauss ? "gauss" : t == KernelType::Lucy ? "lucy" : "heaviside";
}
inline KernelType kernel_from_name(const std::string& s) {
  if (s == "gauss") return KernelType::Gauss;
  if (s == "lucy") return KernelType::Lucy;
  if (s == "heaviside") return KernelType::Heaviside;
  throw std::invalid_argument("unknown kernel '" + s + "' (gauss|lucy|heaviside)");
}

}  // namespace shz
