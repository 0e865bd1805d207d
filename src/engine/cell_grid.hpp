#pragma once
// Uniform cell grid over a bounding box, used for the Verlet-list build and
// for sorting particles by cell (memory locality).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <vector>

#include "core/vec3.hpp"

namespace shz {

struct CellGrid {
  Vec3 lo;
  double size = 1;
  int nx = 1, ny = 1, nz = 1;
  // The axes (0: x, 1: y, 2: z) from the slowest to the fastest in the cells'
  // linear order (index, bin, stencil_runs): by default z, y, x.
  std::array<int, 3> axes{2, 1, 0};

  static CellGrid around(const std::vector<Vec3>& pts, double cell_size) {
    static const std::vector<Vec3> none;
    return around(pts, none, cell_size);
  }
  // Grid over the bounding box of both point sets.
  static CellGrid around(const std::vector<Vec3>& pts, const std::vector<Vec3>& extra, double cell_size) {
    Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (const auto* set : {&pts, &extra})
      for (const Vec3& p : *set) {
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
      }
    if (pts.empty() && extra.empty()) lo = hi = Vec3{};
    return over(lo, hi, cell_size);
  }
  // Grid over the box [lo, hi] (MPI ranks: the whole cell's box, reduced
  // over the ranks, so that every rank bins alike).
  static CellGrid over(const Vec3& lo, const Vec3& hi, double cell_size) {
    CellGrid g;
    g.size = cell_size;
    // Cap the number of cells (a far-flung particle must not allocate the world);
    // a coarser grid is still correct, only slower.
    for (;;) {
      g.nx = std::max(1, static_cast<int>((hi.x - lo.x) / g.size) + 1);
      g.ny = std::max(1, static_cast<int>((hi.y - lo.y) / g.size) + 1);
      g.nz = std::max(1, static_cast<int>((hi.z - lo.z) / g.size) + 1);
      if (static_cast<double>(g.nx) * g.ny * g.nz <= 8.0e6) break;
      g.size *= 2;
    }
    g.lo = lo;
    return g;
  }
  int cx(double v) const { return std::clamp(static_cast<int>((v - lo.x) / size), 0, nx - 1); }
  int cy(double v) const { return std::clamp(static_cast<int>((v - lo.y) / size), 0, ny - 1); }
  int cz(double v) const { return std::clamp(static_cast<int>((v - lo.z) / size), 0, nz - 1); }
  std::array<int, 3> cells() const { return {nx, ny, nz}; }
  // The cell (c[0], c[1], c[2]) = (x, y, z) in the linear order.
  std::int32_t linear(const std::array<int, 3>& c) const {
    const std::array<int, 3> n = cells();
    return (c[axes[0]] * n[axes[1]] + c[axes[1]]) * n[axes[2]] + c[axes[2]];
  }
  std::int32_t index(const Vec3& p) const { return linear({cx(p.x), cy(p.y), cz(p.z)}); }
  std::int32_t count() const { return nx * ny * nz; }

  // The axes from the most cells to the fewest (ties keep x before y before
  // z): as `axes`, the cells in slabs across the longest axis, the shortest
  // fastest (engine/locality_order.hpp says why).
  std::array<int, 3> axes_by_length() const {
    const std::array<int, 3> n = cells();
    std::array<int, 3> ax{0, 1, 2};
    std::stable_sort(ax.begin(), ax.end(), [&](int u, int w) { return n[u] > n[w]; });
    return ax;
  }

  // The binned items (start: bin's counting-sort offsets) of the 3x3x3 cells
  // around cell (x, y, z), as runs [runs[2k], runs[2k + 1]), k < the count
  // returned: the cells c-1, c, c+1 along the fastest axis are consecutive,
  // so each of the (up to) 9 rows along it is one run, in the order of the
  // cells and of their items. *n_items: the runs' total length.
  int stencil_runs(const std::int32_t* start, int x, int y, int z, int runs[18], int* n_items) const {
    const std::array<int, 3> n = cells();
    const int s = axes[0], m = axes[1], f = axes[2];
    std::array<int, 3> c{x, y, z};
    const int f0 = std::max(c[f] - 1, 0), f1 = std::min(c[f] + 1, n[f] - 1);
    const int cs = c[s], cm = c[m];
    int n_runs = 0, total = 0;
    for (int ds = -1; ds <= 1; ++ds) {
      const int ss = cs + ds;
      if (ss < 0 || ss >= n[s]) continue;
      for (int dm = -1; dm <= 1; ++dm) {
        const int mm = cm + dm;
        if (mm < 0 || mm >= n[m]) continue;
        const int row = (ss * n[m] + mm) * n[f];
        runs[2 * n_runs] = start[row + f0];
        runs[2 * n_runs + 1] = start[row + f1 + 1];
        total += runs[2 * n_runs + 1] - runs[2 * n_runs];
        ++n_runs;
      }
    }
    *n_items = total;
    return n_runs;
  }

  // Counting sort of items by cell: start[c]..start[c+1] index into `items`.
  void bin(const std::vector<Vec3>& pts, std::vector<std::int32_t>& start, std::vector<std::int32_t>& items) const {
    static const std::vector<Vec3> none;
    std::vector<std::int32_t> cell, fill;
    bin(pts, none, start, items, cell, fill);
  }
  // The same over pts followed by extra (item k >= pts.size() is extra[k - pts.size()]),
  // with caller-held scratch so that repeated binning does not allocate.
  void bin(const std::vector<Vec3>& pts, const std::vector<Vec3>& extra, std::vector<std::int32_t>& start,
           std::vector<std::int32_t>& items, std::vector<std::int32_t>& cell, std::vector<std::int32_t>& fill) const {
    const std::size_t n = pts.size(), m = n + extra.size();
    start.assign(static_cast<std::size_t>(count()) + 1, 0);
    cell.resize(m);
    for (std::size_t i = 0; i < m; ++i) {
      cell[i] = index(i < n ? pts[i] : extra[i - n]);
      ++start[cell[i] + 1];
    }
    for (std::int32_t c = 0; c < count(); ++c) start[c + 1] += start[c];
    items.resize(m);
    fill.assign(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < m; ++i) items[fill[cell[i]]++] = static_cast<std::int32_t>(i);
  }
};

}  // namespace shz
