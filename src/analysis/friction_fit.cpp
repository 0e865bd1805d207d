#include "analysis/friction_fit.hpp"

#include <gsl/gsl_fit.h>

#include <algorithm>
#include <cmath>

namespace shz {

FrictionFit fit_friction(const CgFields& f, double H, double outer_radius, const FrictionOptions& opt) {
  FrictionFit out;
  const std::size_t nn = f.nodes();
  out.selected.assign(nn, 0);
  if (nn == 0) return out;
  const auto& rho = f.at("density");
  const auto& gd = f.at("gamma_dot");
  const auto& P = f.at("P");
  const auto& tau = f.at("tau");
  const double m = opt.margin >= 0 ? opt.margin : std::max(f.kernel_cutoff, f.spacing);
  const double r_inner = f.r.front() - 0.5 * f.spacing;

  std::vector<std::uint8_t> bulk(nn, 0);
  std::vector<double> dens;
  for (std::size_t iz = 0; iz < f.nz; ++iz)
    for (std::size_t ir = 0; ir < f.nr; ++ir) {
      const double r = f.r[ir], z = f.z[iz];
      if (r >= r_inner + m && r <= outer_radius - m && z >= m && z <= H - m) {
        bulk[f.index(ir, iz)] = 1;
        dens.push_back(rho[f.index(ir, iz)]);
      }
    }
  if (dens.empty()) return out;
  std::nth_element(dens.begin(), dens.begin() + static_cast<long>(dens.size() / 2), dens.end());
  const double rho_bulk = dens[dens.size() / 2];

  std::vector<double> x, y;
  for (std::size_t iz = 0; iz < f.nz; ++iz) {
    auto usable = [&](std::size_t n) {
      return bulk[n] && rho[n] >= opt.density_fraction * rho_bulk && std::isfinite(gd[n]) && std::isfinite(P[n]) &&
             std::isfinite(tau[n]);
    };
    double gmax = 0;
    for (std::size_t ir = 0; ir < f.nr; ++ir)
      if (usable(f.index(ir, iz))) gmax = std::max(gmax, gd[f.index(ir, iz)]);
    if (!(gmax > 0)) continue;
    for (std::size_t ir = 0; ir < f.nr; ++ir) {
      const std::size_t n = f.index(ir, iz);
      if (usable(n) && gd[n] > opt.rate_fraction * gmax) {
        out.selected[n] = 1;
        x.push_back(P[n]);
        y.push_back(tau[n]);
      }
    }
  }
  out.n_points = static_cast<long>(x.size());
  if (x.size() < 2) return out;
  double c1 = 0, cov11 = 0, sumsq = 0;
  if (gsl_fit_mul(x.data(), 1, y.data(), 1, x.size(), &c1, &cov11, &sumsq) == 0) {
    out.mu = c1;
    out.mu_err = std::sqrt(cov11);
  }
  return out;
}

void mark_friction_selection(CgFields& f, const FrictionFit& fit) {
  std::vector<double> v(f.nodes(), 0.0);
  for (std::size_t n = 0; n < v.size() && n < fit.selected.size(); ++n) v[n] = fit.selected[n];
  f.set("friction_selected", "-", std::move(v));
}

}  // namespace shz
