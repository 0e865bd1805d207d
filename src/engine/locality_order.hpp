#pragma once
// The order particles are re-sorted into for memory locality: the cells of
// a grid visited in slabs, or along a Morton (Z-order) curve where the slabs
// would be too big; particles of one cell in their current order.
//
// Slabs: the cells sorted by their coordinate along the grid's longest axis
// (the one with the most cells), then along the middle one, the shortest
// axis fastest. A particle's neighbours then lie in its own slab or in the
// two next to it, so a pair's particles are at most about two slabs apart
// in index, and the pair loop, which runs over the particles in index order,
// reads each slab's partners in a stream that moves along with it. The
// Morton curve's block boundaries put more pairs far apart, and the grid's
// plain order (x fastest) puts particles one cell apart in z a whole layer
// apart in a wide, shallow bed (docs/performance.md, "Memory order").
#include <algorithm>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/vec3.hpp"
#include "engine/cell_grid.hpp"

namespace shz {

// The 21 low bits of v, spread to every third bit (bit k goes to bit 3k).
inline std::uint64_t spread_bits_3(std::uint64_t v) {
  v &= 0x1FFFFF;
  v = (v | v << 32) & 0x1F00000000FFFFull;
  v = (v | v << 16) & 0x1F0000FF0000FFull;
  v = (v | v << 8) & 0x100F00F00F00F00Full;
  v = (v | v << 4) & 0x10C30C30C30C30C3ull;
  v = (v | v << 2) & 0x1249249249249249ull;
  return v;
}

// Morton code of the cell (cx, cy, cz); coordinates of 2^21 and more (only
// on a grid with one or two cells across) share codes, which only costs
// locality.
inline std::uint64_t morton_code(int cx, int cy, int cz) {
  static constexpr std::uint64_t kMax = (1u << 21) - 1;
  const auto c = [](int v) { return std::min<std::uint64_t>(static_cast<std::uint64_t>(v), kMax); };
  return spread_bits_3(c(cx)) | spread_bits_3(c(cy)) << 1 | spread_bits_3(c(cz)) << 2;
}

// Slabs are used while one holds, on average, at most this many particles:
// the particles' data between a pair's two (~130 B each, up to about two
// slabs) should stay in the core's second-level cache while the pair loop
// streams past; 2 048 particles are ~270 KiB, half of a 512 KiB L2.
inline constexpr double kMaxSlabParticles = 2048;

// Whether n particles on grid g are sorted in slabs (else along the Morton curve).
inline bool sorts_in_slabs(std::size_t n, const CellGrid& g) {
  return static_cast<double>(n) / g.cells()[g.axes_by_length()[0]] <= kMaxSlabParticles;
}

// order[k] = the index (into pts) of the particle that goes to position k:
// in slabs, the cells in g's linear order with its axes ranked by length
// (CellGrid::axes_by_length).
// Deterministic: ties (one cell) keep their current relative order.
// The sort key of the point p on grid g, for a sort of n points in all
// (MPI ranks compute it for their own particles on the whole cell's grid
// and n, and rank 0 sorts the whole cell's keys: parallel/sector_domain.cpp).
class LocalityCode {
 public:
  LocalityCode(std::size_t n, const CellGrid& g) : g_(g), slabs_(sorts_in_slabs(n, g)), in_slabs_(g) {
    in_slabs_.axes = g.axes_by_length();
  }
  std::uint64_t operator()(const Vec3& p) const {
    const int x = g_.cx(p.x), y = g_.cy(p.y), z = g_.cz(p.z);
    return slabs_ ? static_cast<std::uint64_t>(in_slabs_.linear({x, y, z})) : morton_code(x, y, z);
  }

 private:
  CellGrid g_;
  bool slabs_;
  CellGrid in_slabs_;
};

inline void locality_order(const std::vector<Vec3>& pts, const CellGrid& g, std::vector<std::int32_t>& order) {
  std::vector<std::pair<std::uint64_t, std::int32_t>> key(pts.size());
  const LocalityCode code(pts.size(), g);
  for (std::size_t i = 0; i < pts.size(); ++i) key[i] = {code(pts[i]), static_cast<std::int32_t>(i)};
  std::sort(key.begin(), key.end());
  order.resize(pts.size());
  for (std::size_t k = 0; k < key.size(); ++k) order[k] = key[k].second;
}

}  // namespace shz
