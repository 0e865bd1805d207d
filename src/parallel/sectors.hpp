#pragma once
// Who owns what when one cell runs on several ranks: equal angular sectors
// of the wedge (or of the full circle), rank r owning the particles at
// angles [r w, (r + 1) w), w = the wedge's angle / ranks. The cell is
// axisymmetric, so sectors are its natural cut; the wedge's periodic faces
// make the first and the last rank neighbours, as its images do for one
// process. Pure functions of a position: every rank computes any particle's
// owner and ghost ranks alike (docs/mpi.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/constants.hpp"
#include "core/vec3.hpp"
#include "geometry/wedge.hpp"

namespace shz::parallel {

struct Sectors {
  int ranks = 1;
  double period = 2 * kPi;  // the wedge's angle (2 pi: the full cell)
  double width = 2 * kPi;   // one sector's angle

  static Sectors of(const Wedge& wedge, int ranks) {
    Sectors s;
    s.ranks = std::max(1, ranks);
    s.period = wedge.periodic() ? wedge.angle : 2 * kPi;
    s.width = s.period / s.ranks;
    return s;
  }
  // The angle of x in [0, period): a particle that crossed a face between
  // two rebuilds counts on the other side's sector, as its wrap will put it.
  double angle(const Vec3& x) const {
    double th = std::atan2(x.y, x.x);
    th -= period * std::floor(th / period);
    return th >= period ? 0.0 : th;
  }
  int owner(const Vec3& x) const {
    return std::min(ranks - 1, static_cast<int>(angle(x) / width));
  }
  // Appends to out the ranks other than `self` whose sector comes within d
  // of x (no repeats, ascending): the distance to a sector's half-plane at
  // angle delta is rho sin(delta) (rho for delta past pi/2), so the sectors
  // overlapping [theta - asin(d/rho), theta + asin(d/rho)], periodically.
  void near(const Vec3& x, double d, int self, std::vector<int>& out) const {
    out.clear();
    if (ranks == 1) return;
    const double rho = std::hypot(x.x, x.y);
    auto all = [&]() {
      for (int r = 0; r < ranks; ++r)
        if (r != self) out.push_back(r);
    };
    if (rho <= d) return all();
    const double half = std::asin(d / rho), th = angle(x);
    const long s0 = static_cast<long>(std::floor((th - half) / width));
    const long s1 = static_cast<long>(std::floor((th + half) / width));
    if (s1 - s0 + 1 >= ranks) return all();
    for (long s = s0; s <= s1; ++s) {
      const int r = static_cast<int>(((s % ranks) + ranks) % ranks);
      if (r != self) out.push_back(r);
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }
  // Sectors thinner than ~3 particle diameters, at the particles' mean
  // radius rho_mean, are refused: there most particles would be ghosts of
  // another rank, and the second cut (r or z) the issue asks for there is
  // not built yet. Throws with the largest rank count that fits. (Nearer
  // the axis the sectors are thinner still; the ghosts' reach then spans
  // more ranks, which the rank halo allows: correct, only dearer.)
  void check(double rho_mean, double diameter) const {
    if (ranks == 1) return;
    const double arc = rho_mean * width;
    if (arc >= 3 * diameter) return;
    const int most = std::max(1, static_cast<int>(std::floor(period * rho_mean / (3 * diameter))));
    auto mm = [](double v) {
      char b[32];
      std::snprintf(b, sizeof b, "%.2f mm", v * 1e3);
      return std::string(b);
    };
    throw std::runtime_error(std::to_string(ranks) + " ranks give angular sectors " + mm(arc) +
                             " wide at the particles' mean radius (r = " + mm(rho_mean) +
                             "), less than 3 particle diameters (" + mm(3 * diameter) + "); use at most " +
                             std::to_string(most) + (most == 1 ? " rank" : " ranks") +
                             " (a second cut in r or z is not implemented: docs/mpi.md)");
  }
};

}  // namespace shz::parallel
