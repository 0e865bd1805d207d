#pragma once
// The (r, z) grid on which coarse-grained fields are sampled. Nodes sit at
// cell centres, r_k = r_min + (k + 1/2) h, so that the same nodes serve the
// smooth kernels (as sample points, volume alpha r_k h^2 each: midpoint rule)
// and the Heaviside bins (as bin centres, the bin volume being exactly that).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>

#include "analysis/analysis_params.hpp"
#include "analysis/kernel.hpp"
#include "core/constants.hpp"

namespace shz {

struct CgGrid {
  double r_min = 0, r_max = 0.075;  // [m]; r_max is rounded up to whole cells
  double z_min = 0, z_max = 0.03;   // [m]
  double spacing = 0.001;           // h [m]
  double wedge_angle_rad = 2 * kPi; // alpha
};

struct GridAxes {
  std::size_t nr = 0, nz = 0;
  double r0 = 0, z0 = 0, h = 0, alpha = 0;
  explicit GridAxes(const CgGrid& g) : r0(g.r_min), z0(g.z_min), h(g.spacing), alpha(g.wedge_angle_rad) {
    if (!(g.spacing > 0) || !(g.r_max > g.r_min) || !(g.z_max > g.z_min) || g.r_min < 0)
      throw std::invalid_argument("coarse-graining grid: need spacing > 0, 0 <= r_min < r_max, z_min < z_max");
    if (!(g.wedge_angle_rad > 0) || g.wedge_angle_rad > 2 * kPi * (1 + 1e-12))
      throw std::invalid_argument("coarse-graining grid: wedge angle must be in (0, 2 pi]");
    // The 1e-9 keeps an exact multiple (e.g. 75 mm / 1 mm) from gaining a cell to rounding.
    nr = static_cast<std::size_t>(std::ceil((g.r_max - g.r_min) / h - 1e-9));
    nz = static_cast<std::size_t>(std::ceil((g.z_max - g.z_min) / h - 1e-9));
  }
  double r(std::size_t k) const { return r0 + (static_cast<double>(k) + 0.5) * h; }
  double z(std::size_t l) const { return z0 + (static_cast<double>(l) + 0.5) * h; }
  std::size_t nodes() const { return nr * nz; }
  std::size_t index(std::size_t ir, std::size_t iz) const { return iz * nr + ir; }
  double node_volume(std::size_t ir) const { return alpha * r(ir) * h * h; }
};

// The grid the run should use: the whole cell from the inner wall (0 for the
// full cell) to the outer wall, from the floor (z = 0) to above the free
// surface by two kernel cutoffs, so that the fall-off of the density at the
// surface is on the grid. Fields outside the walls would only hold kernel
// tails, so the grid stops there.
inline CgGrid cell_grid(double inner_radius, double outer_radius, double filling_height,
                        double wedge_angle_rad, const AnalysisParams& p) {
  const Kernel2D k(p.kernel, p.width, p.grid);
  CgGrid g;
  g.r_min = inner_radius > 0 ? inner_radius : 0;
  g.r_max = outer_radius;
  g.z_min = 0;
  g.z_max = filling_height + 2 * std::max(k.cutoff(), p.grid);
  g.spacing = p.grid;
  g.wedge_angle_rad = wedge_angle_rad;
  return g;
}

}  // namespace shz
