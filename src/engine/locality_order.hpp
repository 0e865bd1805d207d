#pragma once
// The order particles are re-sorted into for memory locality: cells of a
// grid visited along a Morton (Z-order) curve, particles of one cell in their
// current order.
//
// Why not the grid's own linear order (x fastest, then y, then z): in a wide,
// shallow bed, particles one cell apart in z are then a whole horizontal
// layer apart in memory (~20 000 particles in a 200 000-particle cell), so the
// pair loop reads the partners' positions, velocities and spins far from
// where it is. In the 90 000-particle scaling bed 38 % of the pairs joined
// particles more than 2048 indices apart in that order, 4.5 % along the
// Morton curve (docs/performance-history.md).
#include <algorithm>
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

// order[k] = the index (into pts) of the particle that goes to position k.
// Deterministic: ties (one cell) keep their current relative order.
inline void locality_order(const std::vector<Vec3>& pts, const CellGrid& g, std::vector<std::int32_t>& order) {
  std::vector<std::pair<std::uint64_t, std::int32_t>> key(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Vec3& p = pts[i];
    key[i] = {morton_code(g.cx(p.x), g.cy(p.y), g.cz(p.z)), static_cast<std::int32_t>(i)};
  }
  std::sort(key.begin(), key.end());
  order.resize(pts.size());
  for (std::size_t k = 0; k < key.size(); ++k) order[k] = key[k].second;
}

}  // namespace shz
