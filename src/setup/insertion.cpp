#include "setup/insertion.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "core/constants.hpp"

namespace shz {

namespace {
// Sparse hash grid for overlap queries during insertion: insertion happens once
// and the column is sparse, so a map of occupied cells is simpler than a dense grid.
class InsertionGrid {
 public:
  explicit InsertionGrid(double cell) : h_(cell) {}
  void add(const Vec3& x, double R, int idx) {
    cells_[key(ix(x.x), ix(x.y), ix(x.z))].push_back(idx);
    (void)R;
  }
  bool overlaps(const Vec3& x, double R, const std::vector<Vec3>& xs, const std::vector<double>& rs) const {
    const int cx = ix(x.x), cy = ix(x.y), cz = ix(x.z);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          auto it = cells_.find(key(cx + dx, cy + dy, cz + dz));
          if (it == cells_.end()) continue;
          for (int j : it->second) {
            const double rr = R + rs[j];
            if (norm2(xs[j] - x) < rr * rr) return true;
          }
        }
    return false;
  }

 private:
  int ix(double v) const { return static_cast<int>(std::floor(v / h_)); }
  static long long key(int a, int b, int c) {
    return (static_cast<long long>(a) * 73856093LL) ^ (static_cast<long long>(b) * 19349663LL) ^
           (static_cast<long long>(c) * 83492791LL);
  }
  double h_;
  std::unordered_map<long long, std::vector<int>> cells_;
};
}  // namespace

InsertionResult insert_random(const ShearCell& cell, const std::vector<Species>& species, SampleCounts counts,
                              double packing, Rng& rng) {
  std::vector<int> label;
  label.insert(label.end(), counts.A, 0);
  label.insert(label.end(), counts.B, 1);
  for (std::size_t k = label.size(); k > 1; --k) {  // Fisher–Yates with our own RNG
    const std::size_t j = static_cast<std::size_t>(rng.uniform() * k);
    std::swap(label[k - 1], label[j < k ? j : k - 1]);
  }
  std::vector<double> radii(label.size());
  double volume = 0, r_max = 0;
  for (std::size_t k = 0; k < label.size(); ++k) {
    const Species& s = species[label[k]];
    radii[k] = 0.5 * s.diameter * rng.uniform(1.0 - s.polydispersity, 1.0 + s.polydispersity);
    volume += 4.0 / 3.0 * kPi * std::pow(radii[k], 3);
    r_max = std::max(r_max, radii[k]);
  }
  InsertionResult out;
  out.column_height = volume / (packing * cell.floor_area()) + 2 * r_max;
  const double ro = cell.params.outer_radius, ri = cell.inner_radius;
  const double alpha = cell.wedge.angle;
  const bool periodic = cell.wedge.periodic();
  const RotZ plus = cell.wedge.rotation(1), minus = cell.wedge.rotation(-1);
  InsertionGrid grid(2 * r_max);
  std::vector<Vec3> xs;
  std::vector<double> rs;
  for (std::size_t k = 0; k < label.size(); ++k) {
    const double R = radii[k];
    const double r1 = ri + R, r2 = ro - R;
    bool placed = false;
    for (int attempt = 0; attempt < 20000 && !placed; ++attempt) {
      const double r = std::sqrt(rng.uniform(r1 * r1, r2 * r2));
      const double th = rng.uniform(0.0, alpha);
      const double z = rng.uniform(R, out.column_height - R);
      const Vec3 x{r * std::cos(th), r * std::sin(th), z};
      if (grid.overlaps(x, R, xs, rs)) continue;
      if (periodic && (grid.overlaps(plus(x), R, xs, rs) || grid.overlaps(minus(x), R, xs, rs))) continue;
      xs.push_back(x);
      rs.push_back(R);
      grid.add(x, R, static_cast<int>(xs.size() - 1));
      out.particles.add(static_cast<std::int64_t>(k), label[k], R, species[label[k]].density, x);
      placed = true;
    }
    if (!placed) {
      std::ostringstream os;
      os << "insertion failed after " << k << " of " << label.size()
         << " particles: lower prepare.insert_packing (now " << packing << ")";
      throw std::runtime_error(os.str());
    }
  }
  return out;
}

}  // namespace shz
