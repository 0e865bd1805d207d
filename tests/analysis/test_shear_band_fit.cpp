// Erf fit of the angular-velocity profile (issue 3, SPEC §7).
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/coarse_grainer.hpp"
#include "analysis/shear_band_fit.hpp"
#include "synthetic.hpp"

namespace shz {
namespace {

double erf_profile(double r, double Rc, double W) { return 0.5 - 0.5 * std::erf((r - Rc) / W); }

// Standard normal deviate by Box-Muller from the project's portable RNG.
double gauss(Rng& rng) {
  const double u1 = 1 - rng.uniform(), u2 = rng.uniform();
  return std::sqrt(-2 * std::log(u1)) * std::cos(2 * kPi * u2);
}

std::vector<double> nodes_mm(double from, double to, double step) {
  std::vector<double> r;
  for (double x = from; x <= to + 1e-12; x += step) r.push_back(x * 1e-3);
  return r;
}

TEST(ErfFit, RecoversExactProfile) {
  const auto r = nodes_mm(0.5, 74.5, 1.0);
  std::vector<double> y;
  for (double x : r) y.push_back(erf_profile(x, 0.0452, 0.0061));
  const ErfFit f = fit_erf(r, y, 0.0476, 0.01);
  ASSERT_TRUE(f.ok);
  EXPECT_NEAR(f.R_c, 0.0452, 1e-9);
  EXPECT_NEAR(f.W, 0.0061, 1e-9);
  EXPECT_NEAR(f.r2, 1.0, 1e-12);
  EXPECT_EQ(f.n_points, 75);
}

// With independent Gaussian noise of std sigma on every point, the covariance
// (J^T J)^-1 s^2 is the asymptotic covariance of the least-squares estimates,
// so the reported standard errors must match the scatter of the estimates over
// repeated noise draws. 400 draws: the sample std is known to ~3.5 %, and the
// issue's tolerance is 30 %.
TEST(ErfFit, StandardErrorMatchesScatterOverNoiseDraws) {
  const double Rc = 0.045, W = 0.006, sigma = 0.03;
  const auto r = nodes_mm(20.5, 70.5, 1.0);
  Rng rng(2024);
  const int draws = 400;
  double sum_rc = 0, sum_rc2 = 0, sum_w = 0, sum_w2 = 0, err_rc = 0, err_w = 0;
  for (int d = 0; d < draws; ++d) {
    std::vector<double> y;
    for (double x : r) y.push_back(erf_profile(x, Rc, W) + sigma * gauss(rng));
    const ErfFit f = fit_erf(r, y, 0.0476, 0.01);
    ASSERT_TRUE(f.ok);
    sum_rc += f.R_c; sum_rc2 += f.R_c * f.R_c; sum_w += f.W; sum_w2 += f.W * f.W;
    err_rc += f.R_c_err; err_w += f.W_err;
  }
  const double n = draws;
  const double mean_rc = sum_rc / n, mean_w = sum_w / n;
  const double sd_rc = std::sqrt((sum_rc2 - n * mean_rc * mean_rc) / (n - 1));
  const double sd_w = std::sqrt((sum_w2 - n * mean_w * mean_w) / (n - 1));
  // Recovered: mean within 4 standard errors of the mean of the truth.
  EXPECT_NEAR(mean_rc, Rc, 4 * sd_rc / std::sqrt(n));
  EXPECT_NEAR(mean_w, W, 4 * sd_w / std::sqrt(n) + 0.01 * W);  // + the fit's small-sample bias in W
  EXPECT_NEAR((err_rc / n) / sd_rc, 1.0, 0.3);
  EXPECT_NEAR((err_w / n) / sd_w, 1.0, 0.3);
}

TEST(ErfFit, FailsCleanly) {
  const auto r = nodes_mm(0.5, 74.5, 1.0);
  std::vector<double> flat(r.size(), 1.0);
  const ErfFit a = fit_erf(r, flat, 0.0476, 0.005);
  EXPECT_FALSE(a.ok && a.r2 >= 0.9);  // no band: either no fit or no explained variance
  const ErfFit b = fit_erf({0.01, 0.02, 0.03}, {1, 0.5, 0}, 0.02, 0.01);
  EXPECT_FALSE(b.ok);
  EXPECT_EQ(b.n_points, 3);
  std::vector<double> rising;
  for (double x : r) rising.push_back(1 - erf_profile(x, 0.045, 0.006));
  EXPECT_FALSE(fit_erf(r, rising, 0.045, 0.006).ok);  // W < 0 is not a shear band
}

// A hand-made field: omega/omega_o an erf with R_c(z) = R_s - 0.3 z and W(z) =
// 3 mm + 0.2 z, on a 1 mm grid, H = 20 mm, uniform density. The mask: rows
// below 2 mean diameters (2.7 mm x 2) and above H - kernel std (1.22 mm) are
// invalid; z_top = 16 mm falls between nodes 15.5 and 16.5, where the linearly
// interpolated profile is fitted.
TEST(ShearBand, ProfileMaskAndHeadline) {
  const double Rs = 0.0476, H = 0.02, w0 = 0.52;
  CgFields f;
  f.nr = 75; f.nz = 30; f.spacing = 1e-3; f.kernel = "gauss"; f.kernel_width = 1.25e-3;
  f.kernel_cutoff = 3.75e-3; f.kernel_axis_std = 1.218e-3; f.mean_diameter = 2.7e-3;
  for (std::size_t i = 0; i < f.nr; ++i) f.r.push_back((i + 0.5) * 1e-3);
  for (std::size_t i = 0; i < f.nz; ++i) f.z.push_back((i + 0.5) * 1e-3);
  auto Rc = [&](double z) { return Rs - 0.3 * z; };
  auto W = [&](double z) { return 3e-3 + 0.2 * z; };
  std::vector<double> om(f.nodes()), rho(f.nodes());
  for (std::size_t iz = 0; iz < f.nz; ++iz)
    for (std::size_t ir = 0; ir < f.nr; ++ir) {
      const std::size_t n = f.index(ir, iz);
      const bool material = f.z[iz] < H + 1e-3;
      om[n] = material ? w0 * erf_profile(f.r[ir], Rc(f.z[iz]), W(f.z[iz])) : std::nan("");
      rho[n] = material ? 600 : 0;
    }
  f.set("density", "kg/m^3", rho);
  f.set("omega", "rad/s", om);
  const ShearBandProfile p = fit_shear_band(f, w0, H, 0.016, Rs);
  ASSERT_EQ(p.rows.size(), f.nz);
  EXPECT_NEAR(p.z_min_valid, 5.4e-3, 1e-12);
  EXPECT_NEAR(p.z_max_valid, H - 1.218e-3, 1e-12);
  for (const auto& row : p.rows) {
    const bool expect_valid = row.z >= 5.4e-3 && row.z <= H - 1.218e-3;
    EXPECT_EQ(row.valid, expect_valid) << "z = " << row.z;
    if (expect_valid) {
      EXPECT_NEAR(row.R_c, Rc(row.z), 1e-8);
      EXPECT_NEAR(row.W, W(row.z), 1e-8);
    }
  }
  ASSERT_TRUE(p.top.valid);
  EXPECT_DOUBLE_EQ(p.top.z, 0.016);
  // Interpolating two erf profiles is not exactly an erf: within 0.1 % here.
  EXPECT_NEAR(p.top.R_c, Rc(0.016), 1e-3 * Rc(0.016));
  EXPECT_NEAR(p.top.W, W(0.016), 1e-3 * W(0.016));
  // Default z_top = 0.8 H.
  EXPECT_DOUBLE_EQ(fit_shear_band(f, w0, H, -1, Rs).top.z, 0.016);
  const std::string csv = profile_csv(p);
  EXPECT_EQ(csv.rfind("z[m],R_c[m],R_c_err[m],W[m],W_err[m],r2,valid\n", 0), 0u);
}

// End to end through the coarse grainer: a quasi-continuum whose angular
// velocity is an erf with R_c = 45 mm, W = 6 mm at every height. The kernel
// (per-axis std s) convolves the profile: an erf of width W is a Gaussian CDF
// of std W/sqrt(2), so the fitted width is sqrt(W^2 + 2 s^2); the r^2 mass
// weighting of L_z/I_z shifts it out by 3 s^2/r, i.e. the fitted R_c is
// 45 mm - 3 s^2/R_c (~0.1 mm). docs/analysis.md quotes these.
TEST(ShearBand, FitOfCoarseGrainedErfFlowHasKernelBroadening) {
  const double Rc = 0.045, W = 0.006, w0 = 0.52, alpha = kPi / 6;
  Snapshot s;
  s.particles = test::ring_lattice(0.0, 0.075, 0.0, 0.02, 2.5e-4, alpha, 600, [&](const Vec3& x) {
    return cross(Vec3{0, 0, w0 * erf_profile(std::hypot(x.x, x.y), Rc, W)}, x);
  });
  AnalysisParams ap;
  ap.width = 1.25e-3;
  const CgGrid g{0.0, 0.075, 0.0, 0.03, 1e-3, alpha};
  CoarseGrainer cg(ap, g);
  cg.accumulate(s);
  const CgFields f = cg.finalize();
  const ShearBandProfile p = fit_shear_band(f, w0, 0.02, 0.016, 0.0476);
  const double sd = f.kernel_axis_std;
  ASSERT_TRUE(p.top.valid);
  EXPECT_NEAR(p.top.W, std::sqrt(W * W + 2 * sd * sd), 0.01 * W);
  EXPECT_NEAR(p.top.R_c, Rc - 3 * sd * sd / Rc, 0.02e-3);
  int valid = 0;
  for (const auto& row : p.rows) valid += row.valid;
  EXPECT_GE(valid, 12);
}

}  // namespace
}  // namespace shz
