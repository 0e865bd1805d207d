// Kernel normalisation (issue 3: "kernel normalisation for each kernel").
#include <gsl/gsl_integration.h>
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/coarse_grainer.hpp"
#include "analysis/kernel.hpp"
#include "synthetic.hpp"

namespace shz {
namespace {

// int_0^c 2 pi s phi(s) ds by adaptive quadrature: the plane integral of a
// radial kernel. Must be 1 to rounding, since the normalisation is analytic.
template <class K>
double radial_integral(const K& k, double moment_power) {
  struct Ctx { const K* k; double pw; } ctx{&k, moment_power};
  gsl_function F;
  F.function = [](double s, void* p) {
    auto* c = static_cast<Ctx*>(p);
    return 2 * kPi * s * std::pow(s, c->pw) * (*c->k)(s, 0.0);
  };
  F.params = &ctx;
  gsl_integration_workspace* ws = gsl_integration_workspace_alloc(1000);
  double res = 0, err = 0;
  // The cutoff is the upper limit, so the Gaussian's jump there is no problem.
  gsl_integration_qag(&F, 0, k.cutoff() * (1 - 1e-15), 1e-14, 1e-13, 1000, GSL_INTEG_GAUSS61, ws, &res, &err);
  gsl_integration_workspace_free(ws);
  return res;
}

TEST(Kernel, GaussIntegratesToOneOverTruncatedDisc) {
  const GaussKernel2D g(1.25e-3);
  EXPECT_DOUBLE_EQ(g.cutoff(), 3 * 1.25e-3);
  EXPECT_NEAR(radial_integral(g, 0), 1.0, 1e-12);
  EXPECT_EQ(g(0, 3.0001 * 1.25e-3), 0.0);
  // Per-axis variance = half the second radial moment.
  EXPECT_NEAR(std::sqrt(0.5 * radial_integral(g, 2)), g.axis_std(), 1e-12 * g.axis_std() + 1e-18);
}

TEST(Kernel, LucyIntegratesToOne) {
  const LucyKernel2D l(1.25e-3);
  EXPECT_DOUBLE_EQ(l.cutoff(), 3 * 1.25e-3);
  EXPECT_NEAR(radial_integral(l, 0), 1.0, 1e-12);
  EXPECT_EQ(l(3 * 1.25e-3, 0), 0.0);
  EXPECT_NEAR(std::sqrt(0.5 * radial_integral(l, 2)), l.axis_std(), 1e-9 * l.axis_std());
}

// A Cartesian lattice sum at a fine spacing: the 2-D (not just radial)
// normalisation, independent of the polar form above.
TEST(Kernel, LatticeSumsToOne) {
  for (KernelType t : {KernelType::Gauss, KernelType::Lucy}) {
    const Kernel2D k(t, 1e-3, 1e-3);
    const double h = 1e-3 / 40, c = k.cutoff();
    double sum = 0;
    for (double x = -c + h / 2; x < c; x += h)
      for (double y = -c + h / 2; y < c; y += h) sum += k(x + 0.1 * h, y - 0.3 * h) * h * h;
    EXPECT_NEAR(sum, 1.0, 1e-3) << kernel_name(t);
  }
}

TEST(Kernel, HeavisideBinIsExactlyNormalised) {
  const HeavisideBins2D b(1e-3);
  EXPECT_DOUBLE_EQ(b.weight() * 1e-3 * 1e-3, 1.0);
}

// The axisymmetric weight phi_2D/(alpha r): one particle's volume integral over
// the grid is its mass, for each kernel, full cell and wedge. The Heaviside bin
// holds it exactly; the smooth kernels to the grid's midpoint-rule accuracy
// (spacing w/4 here).
TEST(Kernel, AxisymmetricWeightIntegratesToOne) {
  for (double alpha : {2 * kPi, kPi / 6})
    for (KernelType t : {KernelType::Gauss, KernelType::Lucy, KernelType::Heaviside}) {
      AnalysisParams ap;
      ap.kernel = t;
      ap.width = 1e-3;
      const CgGrid g{0.03, 0.05, 0.0, 0.02, 0.25e-3, alpha};
      CoarseGrainer cg(ap, g);
      Snapshot s;
      test::push_particle(s.particles, test::cyl(0.04012, 0.1, 0.01033), {}, 1e-3, 2.5e-6, 0);
      cg.accumulate(s);
      const CgFields f = cg.finalize();
      const GridAxes ax(g);
      double m = 0;
      for (std::size_t iz = 0; iz < f.nz; ++iz)
        for (std::size_t ir = 0; ir < f.nr; ++ir) m += f.at("density")[f.index(ir, iz)] * ax.node_volume(ir);
      EXPECT_NEAR(m / 2.5e-6, 1.0, t == KernelType::Heaviside ? 1e-14 : 1e-3) << kernel_name(t) << " alpha " << alpha;
    }
}

}  // namespace
}  // namespace shz
