#include "analysis/segregation.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/csv.hpp"

namespace shz {

namespace {
void check_species(int s, int n) {
  if (s < 0 || s >= n) throw std::out_of_range("segregation: species index out of range");
}
// An empty `fixed` array means every particle is mobile.
bool glued(const ParticleSample& p, std::size_t i) { return !p.fixed.empty() && p.fixed[i] != 0; }
void check_sizes(const ParticleSample& p) {
  if (p.species.size() != p.size() || (!p.fixed.empty() && p.fixed.size() != p.size()))
    throw std::invalid_argument("segregation: particle arrays of different sizes");
}
}  // namespace

std::vector<SpeciesMeans> species_means(const ParticleSample& p, int n_species) {
  std::vector<SpeciesMeans> out(static_cast<std::size_t>(n_species));
  std::vector<double> sr(out.size(), 0.0), sz(out.size(), 0.0);
  check_sizes(p);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (glued(p, i)) continue;
    const int s = p.species[i];
    check_species(s, n_species);
    ++out[s].count;
    sr[s] += std::hypot(p.x[i].x, p.x[i].y);
    sz[s] += p.x[i].z;
  }
  for (std::size_t s = 0; s < out.size(); ++s) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    out[s].mean_r = out[s].count ? sr[s] / static_cast<double>(out[s].count) : nan;
    out[s].mean_z = out[s].count ? sz[s] / static_cast<double>(out[s].count) : nan;
  }
  return out;
}

Segregation segregation(const ParticleSample& p, const SegregationBins& bins, int n_species) {
  if (bins.n_r < 1 || bins.n_z < 1 || !(bins.r_max > bins.r_min) || !(bins.z_max > bins.z_min))
    throw std::invalid_argument("segregation: bad bins");
  Segregation out;
  out.bins = bins;
  out.species = species_means(p, n_species);
  out.p_r.assign(static_cast<std::size_t>(n_species), std::vector<double>(static_cast<std::size_t>(bins.n_r), 0.0));
  out.p_z.assign(static_cast<std::size_t>(n_species), std::vector<double>(static_cast<std::size_t>(bins.n_z), 0.0));
  const double hr = (bins.r_max - bins.r_min) / bins.n_r, hz = (bins.z_max - bins.z_min) / bins.n_z;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (glued(p, i)) continue;
    const int s = p.species[i];
    const double kr = std::floor((std::hypot(p.x[i].x, p.x[i].y) - bins.r_min) / hr);
    const double kz = std::floor((p.x[i].z - bins.z_min) / hz);
    if (kr >= 0 && kr < bins.n_r) out.p_r[s][static_cast<std::size_t>(kr)] += 1;
    if (kz >= 0 && kz < bins.n_z) out.p_z[s][static_cast<std::size_t>(kz)] += 1;
  }
  for (int s = 0; s < n_species; ++s) {
    const double n = static_cast<double>(out.species[s].count);
    if (n == 0) continue;
    for (double& v : out.p_r[s]) v /= n;
    for (double& v : out.p_z[s]) v /= n;
  }
  return out;
}

std::string segregation_csv(const Segregation& g) {
  csv::Table t;
  t.field("axis").field("lo[m]").field("hi[m]").field("center[m]");
  for (std::size_t k = 0; k < g.species.size(); ++k) t.field(std::string("p_") + static_cast<char>('A' + k));
  t.end_row();
  auto rows = [&](const char* axis, double x0, double x1, int nb, const std::vector<std::vector<double>>& p) {
    const double h = (x1 - x0) / nb;
    for (int k = 0; k < nb; ++k) {
      const double lo = x0 + k * h, hi = k + 1 == nb ? x1 : x0 + (k + 1) * h;
      t.field(axis);
      for (double v : {lo, hi, 0.5 * (lo + hi)}) t.num(v);
      for (const auto& ps : p) t.num(ps[static_cast<std::size_t>(k)]);
      t.end_row();
    }
  };
  rows("r", g.bins.r_min, g.bins.r_max, g.bins.n_r, g.p_r);
  rows("z", g.bins.z_min, g.bins.z_max, g.bins.n_z, g.p_z);
  return t.take();
}

}  // namespace shz
