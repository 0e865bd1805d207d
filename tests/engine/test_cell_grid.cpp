// The cell grid of the neighbour search (engine/cell_grid.hpp): binning and
// the stencil's runs of binned items.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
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

// The stencil's runs against brute force: the points of the cells within one
// cell in every axis, in the grid's linear cell order (one point per cell),
// one run per row along the fastest axis.
void expect_stencils_by_brute_force(const CellCentres& c) {
  std::vector<std::int32_t> start, items;
  c.g.bin(c.pts, start, items);
  const std::array<int, 3> n = c.g.cells();
  for (const Vec3& q : c.pts) {
    const std::array<int, 3> at{c.g.cx(q.x), c.g.cy(q.y), c.g.cz(q.z)};
    int runs[18], n_items = -1;
    const int n_runs = c.g.stencil_runs(start.data(), at[0], at[1], at[2], runs, &n_items);
    std::vector<std::int32_t> expect;
    for (std::int32_t cell = 0; cell < c.g.count(); ++cell)
      for (std::size_t i = 0; i < c.pts.size(); ++i)
        if (c.g.index(c.pts[i]) == cell && std::abs(c.g.cx(c.pts[i].x) - at[0]) <= 1 &&
            std::abs(c.g.cy(c.pts[i].y) - at[1]) <= 1 && std::abs(c.g.cz(c.pts[i].z) - at[2]) <= 1)
          expect.push_back(static_cast<std::int32_t>(i));
    std::vector<std::int32_t> got;
    for (int k = 0; k < n_runs; ++k)
      for (int t = runs[2 * k]; t < runs[2 * k + 1]; ++t) got.push_back(items[static_cast<std::size_t>(t)]);
    EXPECT_EQ(got, expect) << "cell " << at[0] << " " << at[1] << " " << at[2];
    EXPECT_EQ(n_items, static_cast<int>(expect.size()));
    int rows = 1;
    for (const int a : {c.g.axes[0], c.g.axes[1]}) rows *= std::min(at[a] + 1, n[a] - 1) - std::max(at[a] - 1, 0) + 1;
    EXPECT_EQ(n_runs, rows);
  }
}

TEST(CellGrid, StencilRunsAreTheNeighbourCellsInCellOrder) {
  CellCentres c(5, 4, 3);
  ASSERT_EQ(c.g.nx, 5);
  ASSERT_EQ(c.g.ny, 4);
  ASSERT_EQ(c.g.nz, 3);
  ASSERT_EQ(c.g.axes, (std::array<int, 3>{2, 1, 0}));  // x fastest by default
  expect_stencils_by_brute_force(c);
  // In slabs across the longest axis (x), z fastest.
  c.g.axes = c.g.axes_by_length();
  ASSERT_EQ(c.g.axes, (std::array<int, 3>{0, 1, 2}));
  expect_stencils_by_brute_force(c);
  c.g.axes = {1, 2, 0};  // any order
  expect_stencils_by_brute_force(c);
}

TEST(CellGrid, LinearOrderFollowsTheAxes) {
  CellGrid g;
  g.nx = 5, g.ny = 4, g.nz = 3;
  EXPECT_EQ(g.linear({3, 2, 1}), (1 * 4 + 2) * 5 + 3);  // z, y, x
  g.axes = {0, 2, 1};                                  // x slowest, then z, y fastest
  EXPECT_EQ(g.linear({3, 2, 1}), (3 * 3 + 1) * 4 + 2);
  g.nx = 10, g.ny = 40, g.nz = 3;
  EXPECT_EQ(g.axes_by_length(), (std::array<int, 3>{1, 0, 2}));
  g.nx = 5, g.ny = 5, g.nz = 9;
  EXPECT_EQ(g.axes_by_length(), (std::array<int, 3>{2, 0, 1}));  // a tie keeps x before y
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
