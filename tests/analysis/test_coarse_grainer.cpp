// Coarse-graining against synthetic particle sets with known fields (issue 3,
// SPEC §6 checks). Each expected value is derived in the comment above its test.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>

#include "analysis/coarse_grainer.hpp"
#include "analysis/cylindrical.hpp"
#include "synthetic.hpp"

namespace shz {
namespace {

constexpr KernelType kAllKernels[] = {KernelType::Gauss, KernelType::Lucy, KernelType::Heaviside};

AnalysisParams params(KernelType t, double width) {
  AnalysisParams p;
  p.kernel = t;
  p.width = width;
  return p;
}

double volume_integral(const CgFields& f, const CgGrid& g, const std::string& name) {
  const GridAxes ax(g);
  double s = 0;
  for (std::size_t iz = 0; iz < f.nz; ++iz)
    for (std::size_t ir = 0; ir < f.nr; ++ir) s += f.at(name)[f.index(ir, iz)] * ax.node_volume(ir);
  return s;
}

// Uniformly filled annulus: int rho dV = total mass. The grid reaches past the
// material by more than a cutoff, so nothing of any kernel falls off it; what
// remains is the midpoint-rule error of sampling each kernel on the grid
// (zero for the bins, ~1e-4 for the smooth kernels at h < w).
TEST(CoarseGrainer, MassIntegralOfUniformAnnulusEqualsTotalMass) {
  for (double alpha : {2 * kPi, kPi / 6}) {
    Rng rng(7);
    Snapshot s;
    s.particles = test::random_annulus(rng, 20000, 0.02, 0.06, 0.002, 0.018, alpha);
    double M = 0;
    for (double m : s.particles.mass) M += m;
    for (KernelType t : kAllKernels) {
      const CgGrid g{0.01, 0.07, -0.008, 0.028, 1e-3, alpha};
      CoarseGrainer cg(params(t, 1.25e-3), g);
      cg.accumulate(s);
      const double I = volume_integral(cg.finalize(), g, "density");
      EXPECT_NEAR(I / M, 1.0, 0.005) << kernel_name(t) << " alpha " << alpha;
    }
  }
}

// Rigid rotation v = omega_o z x r: omega = L_z/I_z = sum m r v_t phi / sum m r^2 phi
// = omega_o identically, whatever the kernel and the particle positions; and
// gamma_dot = r |grad omega| / 2 = 0.
TEST(CoarseGrainer, RigidRotationGivesOmegaExactly) {
  const double w0 = 0.52;
  for (double alpha : {2 * kPi, kPi / 6}) {
    Rng rng(11);
    Snapshot s;
    s.particles = test::random_annulus(rng, 20000, 0.02, 0.06, 0.002, 0.018, alpha);
    for (std::size_t i = 0; i < s.particles.size(); ++i) s.particles.v[i] = cross(Vec3{0, 0, w0}, s.particles.x[i]);
    for (KernelType t : kAllKernels) {
      const CgGrid g{0.01, 0.07, -0.008, 0.028, 1e-3, alpha};
      CoarseGrainer cg(params(t, 1.25e-3), g);
      cg.accumulate(s);
      const CgFields f = cg.finalize();
      int checked = 0;
      for (std::size_t iz = 0; iz < f.nz; ++iz)
        for (std::size_t ir = 0; ir < f.nr; ++ir) {
          if (f.r[ir] < 0.025 || f.r[ir] > 0.055 || f.z[iz] < 0.005 || f.z[iz] > 0.015) continue;
          const std::size_t n = f.index(ir, iz);
          EXPECT_NEAR(f.at("omega")[n] / w0, 1.0, 1e-6) << kernel_name(t);
          EXPECT_LT(f.at("gamma_dot")[n], 1e-9 * w0) << kernel_name(t);
          ++checked;
        }
      EXPECT_GE(checked, 300);
    }
  }
}

// Why omega is L_z/I_z and not V_theta/r: for uniform density and a rigid
// rotation, V_theta = omega int r'^2 phi dr' / int r' phi dr' = omega (r^2 + s^2)/r
// with s the kernel's std per axis, so V_theta/r = omega (1 + s^2/r^2). The
// quasi-continuum lattice removes sampling noise, so the measured bias must
// match that prediction.
TEST(CoarseGrainer, OmegaFromVthetaHasPredictedKernelBias) {
  const double w0 = 0.52, alpha = kPi / 6;
  Snapshot s;
  s.particles = test::ring_lattice(0.002, 0.06, 0.0, 0.02, 2.5e-4, alpha, 1000,
                                   [&](const Vec3& x) { return cross(Vec3{0, 0, w0}, x); });
  const CgGrid g{0.0, 0.06, 0.0, 0.02, 1e-3, alpha};
  CoarseGrainer cg(params(KernelType::Gauss, 2e-3), g);
  cg.accumulate(s);
  const CgFields f = cg.finalize();
  const double s2 = f.kernel_axis_std * f.kernel_axis_std;
  int checked = 0;
  for (std::size_t iz = 0; iz < f.nz; ++iz)
    for (std::size_t ir = 0; ir < f.nr; ++ir) {
      if (f.r[ir] < 0.010 || f.r[ir] > 0.020 || f.z[iz] < 0.007 || f.z[iz] > 0.013) continue;
      const std::size_t n = f.index(ir, iz);
      const double bias = f.at("omega_vtheta")[n] / w0 - 1, predicted = s2 / (f.r[ir] * f.r[ir]);
      EXPECT_NEAR(bias, predicted, 0.05 * predicted) << "r = " << f.r[ir];
      EXPECT_NEAR(f.at("omega")[n] / w0, 1.0, 1e-12);
      ++checked;
    }
  EXPECT_GT(checked, 30);
}

// omega(r) = omega_o (1.5 - r / 40 mm), v_theta = omega r. SPEC / paper eq. 7:
// dv/dr - v/r = r d(omega)/dr = -omega_o r / 40 mm, dv/dz = 0, so
// gamma_dot = omega_o r / (2 * 40 mm). The kernel average shifts omega by
// O(3 s^2 / r^2) = 0.5 % at r = 25 mm (s = 0.97 mm), well inside 2 %.
TEST(CoarseGrainer, LinearOmegaGivesAnalyticStrainRate) {
  const double w0 = 0.52, L = 0.04, alpha = kPi / 6;
  Snapshot s;
  s.particles = test::ring_lattice(0.02, 0.06, 0.0, 0.01, 2e-4, alpha, 1000, [&](const Vec3& x) {
    const double r = std::hypot(x.x, x.y);
    return cross(Vec3{0, 0, w0 * (1.5 - r / L)}, x);
  });
  for (KernelType t : kAllKernels) {
    const CgGrid g{0.015, 0.065, 0.0, 0.01, 1e-3, alpha};
    CoarseGrainer cg(params(t, 1e-3), g);
    cg.accumulate(s);
    const CgFields f = cg.finalize();
    int checked = 0;
    for (std::size_t iz = 0; iz < f.nz; ++iz)
      for (std::size_t ir = 0; ir < f.nr; ++ir) {
        if (f.r[ir] < 0.025 || f.r[ir] > 0.055 || f.z[iz] < 0.003 || f.z[iz] > 0.007) continue;
        const double expected = w0 * f.r[ir] / (2 * L);
        EXPECT_NEAR(f.at("gamma_dot")[f.index(ir, iz)] / expected, 1.0, 0.02) << kernel_name(t) << " r " << f.r[ir];
        ++checked;
      }
    EXPECT_GT(checked, 100);
  }
}

// Virial theorem for the line-integral contact stress: since the kernel
// integrates to 1 at every point of a branch, int sigma_c dV = sum over
// contacts of int_0^1 R(theta(t)) (f l^T) R(theta(t))^T dt, where R rotates
// into the local basis at the branch point b + t l. The expected value is
// that integral by a 400-point midpoint rule. Particle-particle contacts
// (some crossing the wedge edges) and outer-wall contacts (branch from the
// contact point to the centre).
TEST(CoarseGrainer, VirialVolumeIntegralOfContactStress) {
  const double alpha = kPi / 3, Ro = 0.06;
  Rng rng(3);
  Snapshot s;
  auto add = [&](Vec3 a, Vec3 b, Vec3 f, int i, int j) {
    s.contacts.a.push_back(a); s.contacts.b.push_back(b); s.contacts.force.push_back(f);
    s.contacts.i.push_back(i); s.contacts.j.push_back(j);
  };
  for (int k = 0; k < 3000; ++k) {
    const Vec3 a = test::cyl(std::sqrt(rng.uniform(0.02 * 0.02, 0.057 * 0.057)), rng.uniform(0, alpha), rng.uniform(0.005, 0.015));
    const double ct = rng.uniform(-1, 1), ph = rng.uniform(0, 2 * kPi), st = std::sqrt(1 - ct * ct);
    const Vec3 n{st * std::cos(ph), st * std::sin(ph), ct};
    const double len = rng.uniform(2.3e-3, 3.2e-3);
    Vec3 t = cross(n, Vec3{0.3, -0.5, 0.8});
    t *= 1 / norm(t);
    const double fn = rng.uniform(0.5, 1.5);
    add(a, a - len * n, fn * n + rng.uniform(-0.2, 0.2) * fn * t, k, k + 1);  // repulsive: f along a - b
  }
  for (int k = 0; k < 300; ++k) {
    const double th = rng.uniform(0, alpha), R = rng.uniform(1.2e-3, 1.5e-3);
    const Vec3 a = test::cyl(Ro - R * 0.98, th, rng.uniform(0.005, 0.015)), b = test::cyl(Ro, th, a.z);
    add(a, b, test::cyl(-rng.uniform(0.2, 1.0), th, 0) + Vec3{0, 0, rng.uniform(-0.05, 0.05)}, k, -1);
  }
  double T[3][3] = {};
  for (std::size_t c = 0; c < s.contacts.size(); ++c) {
    const Vec3 l = s.contacts.a[c] - s.contacts.b[c];
    for (int q = 0; q < 400; ++q) {
      const LocalBasis e(s.contacts.b[c] + ((q + 0.5) / 400) * l);
      const Vec3 fl = e.to_local(s.contacts.force[c]), ll = e.to_local(l);
      const double fa[3] = {fl.x, fl.y, fl.z}, la[3] = {ll.x, ll.y, ll.z};
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) T[i][j] += 0.5 * (fa[i] * la[j] + fa[j] * la[i]) / 400;
    }
  }
  const char* names[6] = {"sigma_contact_rr", "sigma_contact_rt", "sigma_contact_rz",
                          "sigma_contact_tt", "sigma_contact_tz", "sigma_contact_zz"};
  const int ia[6] = {0, 0, 0, 1, 1, 2}, ib[6] = {0, 1, 2, 1, 2, 2};
  for (KernelType t : kAllKernels) {
    const CgGrid g{0.01, 0.07, -0.005, 0.025, 0.5e-3, alpha};
    CoarseGrainer cg(params(t, 1e-3), g);
    cg.accumulate(s);
    const CgFields f = cg.finalize();
    double err2 = 0, norm2T = 0;
    for (int k = 0; k < 6; ++k) {
      const double I = volume_integral(f, g, names[k]), E = T[ia[k]][ib[k]];
      const double mult = ia[k] == ib[k] ? 1 : 2;  // off-diagonals count twice in the Frobenius norm
      err2 += mult * (I - E) * (I - E);
      norm2T += mult * E * E;
      if (ia[k] == ib[k]) { EXPECT_NEAR(I / E, 1.0, 0.01) << kernel_name(t) << " " << names[k]; }
    }
    EXPECT_LT(std::sqrt(err2 / norm2T), 0.01) << kernel_name(t);
  }
}

// The Gauss-Legendre rule along a branch against the same contact cut into
// 2000 pieces (each integrated exactly enough by its own rule): the local
// stress field, not just its integral, must agree. Narrow and default widths,
// an oblique 3 mm branch (contact length of the largest particles). Measured:
// Lucy 3e-4 (w = 1.25 mm) to 7.5e-4 (0.5 mm) of the peak; Gauss 2.3e-3 at
// both widths, all of it at nodes seeing the branch cross the 3w cutoff, where
// the truncated Gaussian jumps by 1.1 % of its peak and any fixed rule is
// first-order (the error does not depend on w because the point count scales
// with L / w). The volume integral is unaffected (virial test).
TEST(CoarseGrainer, BranchQuadratureMatchesDenseLineIntegral) {
  const double alpha = kPi / 6;
  const Vec3 b = test::cyl(0.040, 0.2, 0.008), l{1.6e-3, -1.5e-3, 2.1e-3};
  const Vec3 f{0.4, -0.2, 0.9};
  for (KernelType t : {KernelType::Gauss, KernelType::Lucy})
    for (double w : {0.5e-3, 1.25e-3}) {
      const CgGrid g{0.03, 0.05, 0.0, 0.016, 0.25e-3, alpha};
      CoarseGrainer one(params(t, w), g), dense(params(t, w), g);
      Snapshot s1, s2;
      s1.contacts.a = {b + l}; s1.contacts.b = {b}; s1.contacts.force = {f}; s1.contacts.i = {0}; s1.contacts.j = {1};
      const int pieces = 2000;
      for (int k = 0; k < pieces; ++k) {
        s2.contacts.b.push_back(b + (static_cast<double>(k) / pieces) * l);
        s2.contacts.a.push_back(b + (static_cast<double>(k + 1) / pieces) * l);
        s2.contacts.force.push_back(f);
        s2.contacts.i.push_back(0);
        s2.contacts.j.push_back(1);
      }
      one.accumulate(s1);
      dense.accumulate(s2);
      const CgFields F1 = one.finalize(), F2 = dense.finalize();
      for (const char* name : {"sigma_contact_rr", "sigma_contact_rz", "sigma_contact_zz", "sigma_contact_rt"}) {
        const auto& x = F1.at(name);
        const auto& y = F2.at(name);
        double mx = 0, err = 0;
        for (std::size_t n = 0; n < x.size(); ++n) { mx = std::max(mx, std::abs(y[n])); err = std::max(err, std::abs(x[n] - y[n])); }
        EXPECT_LT(err, (t == KernelType::Gauss ? 3e-3 : 1e-3) * mx) << kernel_name(t) << " w " << w << " " << name;
      }
    }
}

// Static column (SPEC §6 check): point-mass stacks on a fine lattice, each
// contact carrying the weight above it, the lowest one held by the floor.
// The density is uniform rho0, so sigma_zz(z) = rho0 g (H - z) in the bulk.
TEST(CoarseGrainer, StaticColumnStressIsHydrostatic) {
  const double alpha = kPi / 6, rho0 = 1000, g0 = 9.81, dr = 2.5e-4, dz = 2.5e-4, H = 0.01;
  const int nstack = 160, nlayer = static_cast<int>(std::lround(H / dz));
  Snapshot s;
  for (int k = 0; k < nstack; ++k) {
    const double r = 0.02 + (k + 0.5) * dr, th = std::fmod(2.399963229728653 * k, alpha);
    const double m = rho0 * alpha * r * dr * dz;
    const int first = static_cast<int>(s.particles.size());
    for (int j = 0; j < nlayer; ++j) test::push_particle(s.particles, test::cyl(r, th, (j + 0.5) * dz), {}, 1e-4, m, 0);
    for (int j = 0; j + 1 < nlayer; ++j) {
      s.contacts.a.push_back(test::cyl(r, th, (j + 0.5) * dz));
      s.contacts.b.push_back(test::cyl(r, th, (j + 1.5) * dz));
      s.contacts.force.push_back({0, 0, -m * g0 * (nlayer - 1 - j)});
      s.contacts.i.push_back(first + j);
      s.contacts.j.push_back(first + j + 1);
    }
    s.contacts.a.push_back(test::cyl(r, th, 0.5 * dz));
    s.contacts.b.push_back(test::cyl(r, th, 0.0));
    s.contacts.force.push_back({0, 0, m * g0 * nlayer});
    s.contacts.i.push_back(first);
    s.contacts.j.push_back(-1);
  }
  for (KernelType t : kAllKernels) {
    const CgGrid g{0.015, 0.065, 0.0, 0.015, 0.5e-3, alpha};
    CoarseGrainer cg(params(t, 1e-3), g);
    cg.accumulate(s);
    const CgFields f = cg.finalize();
    int checked = 0;
    for (std::size_t iz = 0; iz < f.nz; ++iz)
      for (std::size_t ir = 0; ir < f.nr; ++ir) {
        if (f.r[ir] < 0.025 || f.r[ir] > 0.055 || f.z[iz] < 0.003 || f.z[iz] > H - 0.003) continue;
        const std::size_t n = f.index(ir, iz);
        EXPECT_NEAR(f.at("sigma_zz")[n], rho0 * g0 * (H - f.z[iz]), 0.01 * rho0 * g0 * H) << kernel_name(t);
        EXPECT_NEAR(f.at("density")[n], rho0, 0.01 * rho0) << kernel_name(t);
        EXPECT_NEAR(f.at("sigma_rr")[n], 0.0, 1e-9 * rho0 * g0 * H);
        ++checked;
      }
    EXPECT_GT(checked, 100);
  }
}

// Kinetic stress = momentum flux - rho V V. Two point masses per lattice site
// moving at +u and -u along z on top of a rigid rotation: the mean flow is the
// rotation, the fluctuation gives sigma_k_zz = rho u^2 and nothing else (up to
// the rotation's spread inside the kernel, rho (omega s)^2 ~ 4e-3 rho u^2).
TEST(CoarseGrainer, KineticStressIsVelocityFluctuation) {
  const double w0 = 0.52, u = 0.01, alpha = kPi / 6, rho0 = 1000;
  Snapshot s;
  const ParticleSample base =
      test::ring_lattice(0.02, 0.06, 0.0, 0.01, 2.5e-4, alpha, rho0 / 2, [&](const Vec3& x) { return cross(Vec3{0, 0, w0}, x); });
  for (std::size_t i = 0; i < base.size(); ++i)
    for (double sign : {1.0, -1.0})
      test::push_particle(s.particles, base.x[i], base.v[i] + Vec3{0, 0, sign * u}, base.radius[i], base.mass[i], 0);
  const CgGrid g{0.015, 0.065, 0.0, 0.01, 1e-3, alpha};
  CoarseGrainer cg(params(KernelType::Gauss, 1e-3), g);
  cg.accumulate(s);
  const CgFields f = cg.finalize();
  for (std::size_t iz = 0; iz < f.nz; ++iz)
    for (std::size_t ir = 0; ir < f.nr; ++ir) {
      if (f.r[ir] < 0.025 || f.r[ir] > 0.055 || f.z[iz] < 0.003 || f.z[iz] > 0.007) continue;
      const std::size_t n = f.index(ir, iz);
      const double rho = f.at("density")[n];
      EXPECT_NEAR(f.at("sigma_kinetic_zz")[n] / (rho * u * u), 1.0, 1e-6);
      EXPECT_LT(std::abs(f.at("sigma_kinetic_tt")[n]), 0.01 * rho * u * u);
      EXPECT_LT(std::abs(f.at("sigma_kinetic_rz")[n]), 1e-6 * rho * u * u);
      EXPECT_NEAR(f.at("V_z")[n], 0.0, 1e-12);
      EXPECT_NEAR(f.at("P")[n], (f.at("sigma_kinetic_rr")[n] + f.at("sigma_kinetic_tt")[n] + rho * u * u) / 3,
                  1e-6 * rho * u * u);
    }
}

Snapshot random_snapshot(std::uint64_t seed, double alpha) {
  Rng rng(seed);
  Snapshot s;
  s.particles = test::random_annulus(rng, 3000, 0.005, 0.07, 0.001, 0.02, alpha);
  for (auto& v : s.particles.v) v = {rng.uniform(-0.03, 0.03), rng.uniform(-0.03, 0.03), rng.uniform(-0.01, 0.01)};
  for (std::size_t k = 0; k + 1 < s.particles.size(); k += 2) {
    s.contacts.a.push_back(s.particles.x[k]);
    s.contacts.b.push_back(s.particles.x[k] + Vec3{rng.uniform(-2e-3, 2e-3), rng.uniform(-2e-3, 2e-3), rng.uniform(-2e-3, 2e-3)});
    s.contacts.force.push_back({rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)});
    s.contacts.i.push_back(static_cast<int>(k));
    s.contacts.j.push_back(static_cast<int>(k + 1));
  }
  s.lambda = 80 + static_cast<double>(seed);
  return s;
}

bool bit_identical(const CgFields& a, const CgFields& b) {
  if (a.fields.size() != b.fields.size() || a.samples != b.samples) return false;
  for (std::size_t k = 0; k < a.fields.size(); ++k) {
    const auto& x = a.fields[k].values;
    const auto& y = b.fields[k].values;
    if (a.fields[k].name != b.fields[k].name || x.size() != y.size() ||
        std::memcmp(x.data(), y.data(), x.size() * sizeof(double)) != 0)
      return false;
  }
  return std::memcmp(&a.mean_diameter, &b.mean_diameter, sizeof(double)) == 0;
}

// Checkpoint round trip: the restored accumulator finalises to the same bits,
// and continuing after a restore equals never having stopped.
TEST(CoarseGrainer, BundleRoundTripIsBitIdentical) {
  for (KernelType t : kAllKernels) {
    const CgGrid g{0.0, 0.075, 0.0, 0.025, 1e-3, kPi / 6};
    CoarseGrainer straight(params(t, 1.25e-3), g), first(params(t, 1.25e-3), g);
    for (std::uint64_t k = 1; k <= 3; ++k) straight.accumulate(random_snapshot(k, kPi / 6));
    for (std::uint64_t k = 1; k <= 2; ++k) first.accumulate(random_snapshot(k, kPi / 6));
    const DataBundle b = first.to_bundle();
    CoarseGrainer restored = CoarseGrainer::from_bundle(b);
    EXPECT_TRUE(bit_identical(first.finalize(), restored.finalize())) << kernel_name(t);
    restored.accumulate(random_snapshot(3, kPi / 6));
    EXPECT_EQ(restored.samples(), 3);
    EXPECT_TRUE(bit_identical(straight.finalize(), restored.finalize())) << kernel_name(t);
    EXPECT_EQ(restored.finalize().lambda_first, 81.0);
    EXPECT_EQ(restored.finalize().lambda_last, 83.0);
  }
}

TEST(CoarseGrainer, ThreadCountDoesNotChangeBits) {
  const CgGrid g{0.0, 0.075, 0.0, 0.025, 1e-3, 2 * kPi};
  const Snapshot s = random_snapshot(5, 2 * kPi);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  CoarseGrainer one(params(KernelType::Gauss, 1.25e-3), g);
  one.accumulate(s);
  omp_set_num_threads(4);
  CoarseGrainer four(params(KernelType::Gauss, 1.25e-3), g);
  four.accumulate(s);
  omp_set_num_threads(saved);
  EXPECT_TRUE(bit_identical(one.finalize(), four.finalize()));
}

TEST(CoarseGrainer, EmptyRegionsAreNaNAndCsvHasUnits) {
  const CgGrid g{0.0, 0.01, 0.0, 0.005, 1e-3, 2 * kPi};
  CoarseGrainer cg(params(KernelType::Gauss, 0.5e-3), g);
  Snapshot s;
  test::push_particle(s.particles, {0.002, 0, 0.002}, {0, 0.001, 0}, 5e-4, 1e-6, 1);
  cg.accumulate(s);
  const CgFields f = cg.finalize();
  EXPECT_TRUE(std::isnan(f.at("omega")[f.index(9, 4)]));
  EXPECT_EQ(f.at("density")[f.index(9, 4)], 0.0);
  EXPECT_TRUE(std::isfinite(f.at("omega")[f.index(1, 1)]));
  EXPECT_NEAR(f.mean_diameter, 1e-3, 1e-9);
  const std::string csv = fields_csv(f);
  EXPECT_EQ(csv.rfind("r[m],z[m],density[kg/m^3],volume_fraction[-],", 0), 0u);
  EXPECT_NE(csv.find("omega[rad/s]"), std::string::npos);
  EXPECT_NE(csv.find("gamma_dot[1/s]"), std::string::npos);
  EXPECT_NE(csv.find("sigma_contact_rt[Pa]"), std::string::npos);
  EXPECT_NE(csv.find(",nan"), std::string::npos);
  std::size_t lines = 0;
  for (char c : csv) lines += c == '\n';
  EXPECT_EQ(lines, f.nodes() + 1);
  const DataBundle b = f.to_bundle();
  EXPECT_EQ(b.attr("unit.omega"), "rad/s");
  EXPECT_EQ(b.doubles("field.density").size(), f.nodes());
}

TEST(CoarseGrainer, RejectsUnknownSpecies) {
  CoarseGrainer cg(params(KernelType::Gauss, 1e-3), CgGrid{});
  Snapshot s;
  test::push_particle(s.particles, {0.02, 0, 0.01}, {}, 1e-3, 1e-6, 2);
  EXPECT_THROW(cg.accumulate(s), std::out_of_range);
}

}  // namespace
}  // namespace shz
