// Macroscopic friction fit (issue 3, SPEC §7).
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/friction_fit.hpp"
#include "core/rng.hpp"

namespace shz {
namespace {

// A hand-made field over a 75 x 30 mm grid, H = 20 mm: hydrostatic P,
// gamma_dot a Gaussian band around R_c(z) of height-dependent amplitude, and
// tau = mu P (1 + 2 % noise) inside the band but a much smaller tau outside,
// so that a fit including non-band nodes would be visibly off. Expected
// selection: bulk nodes (margin = cutoff 3.75 mm from floor, surface, axis
// and outer wall) with gamma_dot > 0.8 max of their row, i.e. |r - R_c| <
// sqrt(2 ln 1.25) * 3 mm = 2.0 mm.
TEST(Friction, SelectsBandCentreAndFitsThroughOrigin) {
  const double H = 0.02, Ro = 0.075, mu = 0.23;
  CgFields f;
  f.nr = 75; f.nz = 30; f.spacing = 1e-3; f.kernel_cutoff = 3.75e-3;
  for (std::size_t i = 0; i < f.nr; ++i) f.r.push_back((i + 0.5) * 1e-3);
  for (std::size_t i = 0; i < f.nz; ++i) f.z.push_back((i + 0.5) * 1e-3);
  std::vector<double> rho(f.nodes()), gd(f.nodes()), P(f.nodes()), tau(f.nodes());
  Rng rng(9);
  long expected = 0;
  for (std::size_t iz = 0; iz < f.nz; ++iz)
    for (std::size_t ir = 0; ir < f.nr; ++ir) {
      const std::size_t n = f.index(ir, iz);
      const double r = f.r[ir], z = f.z[iz], rc = 0.046 - 0.3 * z;
      const bool material = z < H;
      rho[n] = material ? 620 : 0;
      P[n] = material ? 620 * 9.81 * (H - z) + 5 : 0;
      gd[n] = material ? (1 + 10 * z) * std::exp(-(r - rc) * (r - rc) / (2 * 3e-3 * 3e-3)) : std::nan("");
      const bool band = std::abs(r - rc) < std::sqrt(2 * std::log(1.25)) * 3e-3;
      tau[n] = band ? mu * P[n] * (1 + 0.02 * (rng.uniform() - 0.5)) : 0.3 * mu * P[n];
      const bool bulk = r >= 3.75e-3 && r <= Ro - 3.75e-3 && z >= 3.75e-3 && z <= H - 3.75e-3;
      expected += bulk && band;
    }
  f.set("density", "kg/m^3", rho);
  f.set("gamma_dot", "1/s", gd);
  f.set("P", "Pa", P);
  f.set("tau", "Pa", tau);
  const FrictionFit fit = fit_friction(f, H, Ro);
  EXPECT_EQ(fit.n_points, expected);
  EXPECT_GT(fit.n_points, 20);
  EXPECT_NEAR(fit.mu, mu, 0.01 * mu);
  EXPECT_GT(fit.mu_err, 0);
  EXPECT_LT(fit.mu_err, 0.01 * mu);
  for (std::size_t iz = 0; iz < f.nz; ++iz)
    for (std::size_t ir = 0; ir < f.nr; ++ir)
      if (fit.selected[f.index(ir, iz)]) {
        EXPECT_GE(f.z[iz], 3.75e-3);
        EXPECT_LE(f.z[iz], H - 3.75e-3);
      }
  mark_friction_selection(f, fit);
  double count = 0;
  for (double v : f.at("friction_selected")) count += v;
  EXPECT_EQ(count, static_cast<double>(expected));
}

TEST(Friction, NoBandGivesNoFit) {
  CgFields f;
  f.nr = 10; f.nz = 10; f.spacing = 1e-3; f.kernel_cutoff = 1e-3;
  for (std::size_t i = 0; i < 10; ++i) { f.r.push_back((i + 0.5) * 1e-3); f.z.push_back((i + 0.5) * 1e-3); }
  f.set("density", "kg/m^3", std::vector<double>(100, 600));
  f.set("gamma_dot", "1/s", std::vector<double>(100, 0.0));
  f.set("P", "Pa", std::vector<double>(100, 10.0));
  f.set("tau", "Pa", std::vector<double>(100, 1.0));
  const FrictionFit fit = fit_friction(f, 0.008, 0.01);
  EXPECT_EQ(fit.n_points, 0);
  EXPECT_TRUE(std::isnan(fit.mu));
}

}  // namespace
}  // namespace shz
