#include "parallel/rank_regions.hpp"

#include <cstdio>
#include <limits>
#include <stdexcept>

namespace shz::parallel {

namespace {

// The cut leaving m of the sorted values below it (midway between the m-th
// and the (m+1)-th): the same values in any order give the same bits.
double cut_at(const std::vector<double>& sorted, long long m, double fallback) {
  const auto n = static_cast<long long>(sorted.size());
  if (n == 0) return fallback;
  if (m <= 0) return sorted.front();
  if (m >= n) return std::nextafter(sorted.back(), std::numeric_limits<double>::infinity());
  return 0.5 * (sorted[static_cast<std::size_t>(m - 1)] + sorted[static_cast<std::size_t>(m)]);
}

std::string mm(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f mm", v * 1e3);
  return b;
}

}  // namespace

RankRegions RankRegions::sectors(const Wedge& wedge, int ranks) {
  RankRegions r;
  r.ranks_ = std::max(1, ranks);
  r.period_ = wedge.periodic() ? wedge.angle : 2 * kPi;
  r.first_ = {0, r.ranks_};
  r.cuts_.assign(1, {});
  for (int s = 1; s < r.ranks_; ++s) r.cuts_[0].push_back(r.period_ * s / r.ranks_);
  return r;
}

RankRegions RankRegions::layout(const Wedge& wedge, int ranks, int bands, const std::vector<Vec3>& x) {
  RankRegions r = sectors(wedge, ranks);
  const int nb = std::clamp(bands, 1, r.ranks_);
  const int base = r.ranks_ / nb, rem = r.ranks_ % nb;
  r.first_.assign(1, 0);
  for (int b = 0; b < nb; ++b) r.first_.push_back(r.first_.back() + base + (b >= nb - rem ? 1 : 0));
  return r.rebalanced(x);
}

RankRegions RankRegions::rebalanced(const std::vector<Vec3>& x) const {
  RankRegions r = *this;
  const int nb = bands();
  const auto n = static_cast<long long>(x.size());
  std::vector<double> rho(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) rho[i] = std::hypot(x[i].x, x[i].y);
  // Band b holds the fraction (its sectors) / ranks of the particles.
  std::vector<double> sorted = rho;
  std::sort(sorted.begin(), sorted.end());
  r.edges_.clear();
  for (int b = 1; b < nb; ++b)
    r.edges_.push_back(
        cut_at(sorted, static_cast<long long>(first_[b]) * n / ranks_, r.edges_.empty() ? 0.0 : r.edges_.back()));
  std::vector<std::vector<double>> th(static_cast<std::size_t>(nb));
  for (std::size_t i = 0; i < x.size(); ++i) th[static_cast<std::size_t>(r.band(rho[i]))].push_back(angle(x[i]));
  r.cuts_.assign(static_cast<std::size_t>(nb), {});
  for (int b = 0; b < nb; ++b) {
    auto& t = th[static_cast<std::size_t>(b)];
    std::sort(t.begin(), t.end());
    const int k = sectors_in(b);
    const auto m = static_cast<long long>(t.size());
    for (int s = 1; s < k; ++s) r.cuts_[b].push_back(cut_at(t, s * m / k, period_ * s / k));
  }
  return r;
}

void RankRegions::near(const Vec3& x, double d, int self, std::vector<int>& out) const {
  out.clear();
  if (ranks_ == 1) return;
  const double rho = std::hypot(x.x, x.y), th = angle(x);
  const double half = rho > d ? std::asin(d / rho) : kPi;
  const bool every_angle = 2 * half >= period_;
  const int nb = bands();
  for (int b = 0; b < nb; ++b) {
    if (b > 0 && rho + d < edges_[b - 1]) continue;
    if (b < nb - 1 && rho - d > edges_[b]) continue;
    const auto& c = cuts_[b];
    const int k = sectors_in(b);
    for (int s = 0; s < k; ++s) {
      const int r = first_[b] + s;
      if (r == self) continue;
      bool hit = every_angle;
      const double a0 = s == 0 ? 0.0 : c[s - 1], a1 = s == k - 1 ? period_ : c[s];
      // Periodically: x's angle range shifted by one period either way.
      for (int w = -1; w <= 1 && !hit; ++w) {
        const double t = th + w * period_;
        hit = a0 <= t + half && t - half <= a1;
      }
      if (hit) out.push_back(r);
    }
  }
}

std::vector<long> RankRegions::counts(const std::vector<Vec3>& x) const {
  std::vector<long> c(static_cast<std::size_t>(ranks_), 0);
  for (const Vec3& v : x) ++c[static_cast<std::size_t>(owner(v))];
  return c;
}

double RankRegions::imbalance(const std::vector<long>& counts) {
  long sum = 0, most = 0;
  for (long c : counts) {
    sum += c;
    most = std::max(most, c);
  }
  if (sum == 0) return 1.0;
  return static_cast<double>(most) * static_cast<double>(counts.size()) / static_cast<double>(sum);
}

double RankRegions::thinnest(const std::vector<Vec3>& x, double diameter) const {
  if (ranks_ == 1 || x.empty()) return std::numeric_limits<double>::infinity();
  const int nb = bands();
  std::vector<double> sum(static_cast<std::size_t>(nb), 0.0);
  std::vector<long> cnt(static_cast<std::size_t>(nb), 0);
  double lo_all = std::numeric_limits<double>::infinity(), hi_all = 0;
  for (const Vec3& v : x) {
    const double rho = std::hypot(v.x, v.y);
    const auto b = static_cast<std::size_t>(band(rho));
    sum[b] += rho;
    ++cnt[b];
    lo_all = std::min(lo_all, rho);
    hi_all = std::max(hi_all, rho);
  }
  double thin = std::numeric_limits<double>::infinity();
  for (int b = 0; b < nb; ++b) {
    const double lo = b == 0 ? std::max(0.0, lo_all - 0.5 * diameter) : edges_[b - 1];
    const double hi = b == nb - 1 ? hi_all + 0.5 * diameter : edges_[b];
    const double mean = cnt[b] > 0 ? sum[b] / static_cast<double>(cnt[b]) : 0.5 * (lo + hi);
    const auto& c = cuts_[b];
    const int k = sectors_in(b);
    for (int s = 0; s < k; ++s) {
      const double a0 = s == 0 ? 0.0 : c[s - 1], a1 = s == k - 1 ? period_ : c[s];
      double w = mean * (a1 - a0);
      if (nb > 1) w = std::min(w, hi - lo);
      thin = std::min(thin, w);
    }
  }
  return thin;
}

std::string RankRegions::describe() const {
  const int nb = bands();
  if (nb == 1) return std::to_string(ranks_) + (ranks_ == 1 ? " region" : " angular sectors");
  std::string s = std::to_string(nb) + " radial bands x ";
  bool even = true;
  for (int b = 1; b < nb; ++b) even = even && sectors_in(b) == sectors_in(0);
  if (even) return s + std::to_string(sectors_in(0)) + " sectors";
  for (int b = 0; b < nb; ++b) {
    if (b) s += '+';
    s += std::to_string(sectors_in(b));
  }
  return s + " sectors";
}

RankRegions RankRegions::balanced(const Wedge& wedge, int ranks, const std::vector<Vec3>& x, double diameter) {
  if (ranks <= 1 || x.empty()) return sectors(wedge, ranks);
  const double need = kMinRegionDiameters * diameter;
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for (const Vec3& v : x) {
    const double rho = std::hypot(v.x, v.y);
    lo = std::min(lo, rho);
    hi = std::max(hi, rho);
  }
  const double extent = hi - std::max(0.0, lo - 0.5 * diameter) + 0.5 * diameter;
  // The widest layout for k ranks: pure sectors when they fit, else the band
  // layout whose thinnest region is widest (bands no thinner than `need` on
  // average: more bands cannot fit).
  auto best_of = [&](int k, double& width) {
    RankRegions best = layout(wedge, k, 1, x);
    width = best.thinnest(x, diameter);
    if (width >= need) return best;
    for (int nb = 2; nb <= k && extent >= nb * need; ++nb) {
      RankRegions r = layout(wedge, k, nb, x);
      const double w = r.thinnest(x, diameter);
      if (w > width) {
        best = std::move(r);
        width = w;
      }
    }
    return best;
  };
  double width = 0;
  RankRegions best = best_of(ranks, width);
  if (width >= need) return best;
  int most = 1;
  for (int k = ranks - 1; k >= 2 && most == 1; --k) {
    double w = 0;
    best_of(k, w);
    if (w >= need) most = k;
  }
  throw std::runtime_error(std::to_string(ranks) + " ranks give regions at most " + mm(width) + " wide (" +
                           best.describe() + ", balanced by particle count), less than 3 particle diameters (" +
                           mm(need) + "); use at most " + std::to_string(most) + (most == 1 ? " rank" : " ranks") +
                           " (docs/mpi.md, \"Limits\")");
}

}  // namespace shz::parallel
