// The cell grid of the neighbour search (engine/cell_grid.hpp): binning and
// the stencil's runs of binned items.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <vector>

#include "core/rng.hpp"
#include "engine/cell_grid.hpp"

namespace shz {
namespace {

// One point at the centre of every cell of an nx x ny x nz grid of unit
// cells, in a shuffled order, and the grid over them.
struct CellCentres {
  std::vector<Vec3> pts;
  CellGrid g;
  CellCentres(int nx, int ny, int nz) {
    for (int z = 0; z < nz; ++z)
      for (int y = 0; y < ny; ++y)
        for (int x = 0; x < nx; ++x) pts.push_back({x + 0.5, y + 0.5, z + 0.5});
    Rng rng(7);
    for (std::size_t i = pts.size() - 1; i > 0; --i)
      std::swap(pts[i], pts[static_cast<std::size_t>(rng.uniform() * static_cast<double>(i + 1))]);
    // The bounding box spans nx - 1 cell widths from the first centre to the
    // last, so unit cells give nx cells per axis (CellGrid::around).
    g = CellGrid::around(pts, 1.0);
  }
};

TEST(CellGrid, StencilRunsAreTheNeighbourCellsInCellOrder) {
  const CellCentres c(5, 4, 3);
  ASSERT_EQ(c.g.nx, 5);
  ASSERT_EQ(c.g.ny, 4);
  ASSERT_EQ(c.g.nz, 3);
  std::vector<std::int32_t> start, items;
  c.g.bin(c.pts, start, items);
  for (const Vec3& q : c.pts) {
    const int x = c.g.cx(q.x), y = c.g.cy(q.y), z = c.g.cz(q.z);
    int runs[18], n_items = -1;
    const int n_runs = c.g.stencil_runs(start.data(), x, y, z, runs, &n_items);
    // Expected, by brute force: the points of the cells within one cell in
    // every axis, in the grid's linear cell order (one point per cell).
    std::vector<std::int32_t> expect;
    for (std::int32_t cell = 0; cell < c.g.count(); ++cell)
      for (std::size_t i = 0; i < c.pts.size(); ++i)
        if (c.g.index(c.pts[i]) == cell && std::abs(c.g.cx(c.pts[i].x) - x) <= 1 &&
            std::abs(c.g.cy(c.pts[i].y) - y) <= 1 && std::abs(c.g.cz(c.pts[i].z) - z) <= 1)
          expect.push_back(static_cast<std::int32_t>(i));
    std::vector<std::int32_t> got;
    for (int k = 0; k < n_runs; ++k)
      for (int t = runs[2 * k]; t < runs[2 * k + 1]; ++t) got.push_back(items[static_cast<std::size_t>(t)]);
    EXPECT_EQ(got, expect) << "cell " << x << " " << y << " " << z;
    EXPECT_EQ(n_items, static_cast<int>(expect.size()));
    // One run per row (y, z) of the stencil inside the grid.
    const int rows_y = std::min(y + 1, c.g.ny - 1) - std::max(y - 1, 0) + 1;
    const int rows_z = std::min(z + 1, c.g.nz - 1) - std::max(z - 1, 0) + 1;
    EXPECT_EQ(n_runs, rows_y * rows_z);
  }
}

TEST(CellGrid, StencilOfTheCentreAndOfACorner) {
  const CellCentres c(3, 3, 3);
  std::vector<std::int32_t> start, items;
  c.g.bin(c.pts, start, items);
  int runs[18], n_items = 0;
  // The centre sees all 27 cells in 9 rows of 3; a corner 8 cells in 4 rows of 2.
  EXPECT_EQ(c.g.stencil_runs(start.data(), 1, 1, 1, runs, &n_items), 9);
  EXPECT_EQ(n_items, 27);
  EXPECT_EQ(c.g.stencil_runs(start.data(), 0, 2, 0, runs, &n_items), 4);
  EXPECT_EQ(n_items, 8);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(runs[2 * k + 1] - runs[2 * k], 2);
}

}  // namespace
}  // namespace shz
