#include "analysis/coarse_grainer.hpp"

#include <gsl/gsl_integration.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "analysis/cylindrical.hpp"

namespace shz {

namespace {

constexpr int kMaxGl = 32;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Node range [lo, hi] along one axis whose coordinates x0 + (k + 1/2) h lie
// within [a, b]; empty (lo > hi) if none.
struct Span { long lo, hi; };
Span node_span(double a, double b, double x0, double h, std::size_t n) {
  double lo = std::ceil((a - x0) / h - 0.5), hi = std::floor((b - x0) / h - 0.5);
  lo = std::max(lo, 0.0);
  hi = std::min(hi, static_cast<double>(n) - 1);
  if (!(lo <= hi)) return {0, -1};
  return {static_cast<long>(lo), static_cast<long>(hi)};
}

const char* kContactNames[9] = {"rr", "rt", "rz", "tr", "tt", "tz", "zr", "zt", "zz"};

std::string species_letter(int s) { return std::string(1, static_cast<char>('A' + s)); }

// Bundle names of the particle channels, in channel order.
std::vector<std::string> particle_channel_names(int n_species) {
  std::vector<std::string> names = {"mass", "p_r", "p_t", "p_z", "L_z", "I_z", "flux_rr", "flux_rt",
                                    "flux_rz", "flux_tt", "flux_tz", "flux_zz", "volume"};
  for (int s = 0; s < n_species; ++s) {
    names.push_back("volume_" + species_letter(s));
    names.push_back("number_" + species_letter(s));
  }
  return names;
}

}  // namespace

CoarseGrainer::CoarseGrainer(const AnalysisParams& params, const CgGrid& grid, int n_species)
    : params_(params), grid_(grid), axes_(grid), kernel_(params.kernel, params.width, grid.spacing),
      n_species_(n_species), lambda_first_(kNaN), lambda_last_(kNaN) {
  if (n_species < 1 || n_species > 26) throw std::invalid_argument("coarse grainer: species count must be in [1, 26]");
  part_.assign(axes_.nodes() * pc(), 0.0);
  cont_.assign(axes_.nodes() * kCc, 0.0);
  for (std::size_t k = 0; k < axes_.nr; ++k) inv_ar_.push_back(1 / (axes_.alpha * axes_.r(k)));
  // GSL's tables rather than hard-coded abscissae: exact to double precision
  // for every order used.
  gl_.resize(kMaxGl + 1);
  for (int n = 1; n <= kMaxGl; ++n) {
    gsl_integration_glfixed_table* t = gsl_integration_glfixed_table_alloc(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      double x, w;
      gsl_integration_glfixed_point(0.0, 1.0, static_cast<std::size_t>(i), &x, &w, t);
      gl_[n].push_back({x, w});
    }
    gsl_integration_glfixed_table_free(t);
  }
}

// Enough points that the spacing along the branch is below one kernel standard
// deviation (plus two): for a Gaussian of std s over a segment of length L the
// n-point rule errs by ~ (L/2s)^{2n}/(2n)!, < 1e-4 relative for the contact
// lengths of dense packings (L <= 1.1 d) at any width. The volume integral of
// the stress does not depend on this at all (the weights sum to 1).
int CoarseGrainer::branch_quadrature_points(double length) const {
  const double s = kernel_.axis_std();
  const double n = 2 + std::ceil(length / s);
  return static_cast<int>(std::clamp(n, 2.0, static_cast<double>(kMaxGl)));
}

void CoarseGrainer::accumulate(const Snapshot& s) {
  accumulate_particles(s.particles);
  if (kernel_.smooth()) accumulate_contacts_smooth(s.contacts);
  else accumulate_contacts_bins(s.contacts);
  if (samples_ == 0) lambda_first_ = s.lambda;
  lambda_last_ = s.lambda;
  ++samples_;
}

void CoarseGrainer::accumulate_particles(const ParticleSample& p) {
  const std::size_t n = p.size(), npc = pc();
  if (p.v.size() != n || p.radius.size() != n || p.mass.size() != n || p.species.size() != n)
    throw std::invalid_argument("coarse grainer: particle arrays of different sizes");
  // What each particle deposits, in its own local basis.
  std::vector<double> rz(2 * n), q(n * npc, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const int sp = p.species[i];
    if (sp < 0 || sp >= n_species_) throw std::out_of_range("coarse grainer: species index out of range");
    const LocalBasis e(p.x[i]);
    const Vec3 v = e.to_local(p.v[i]);  // (v_r, v_theta, v_z)
    const double m = p.mass[i], R = p.radius[i], vol = 4.0 / 3.0 * kPi * R * R * R;
    double* Q = &q[i * npc];
    Q[kMass] = m;
    Q[kPr] = m * v.x; Q[kPt] = m * v.y; Q[kPz] = m * v.z;
    Q[kLz] = m * e.r * v.y; Q[kIz] = m * e.r * e.r;
    Q[kFrr] = m * v.x * v.x; Q[kFrt] = m * v.x * v.y; Q[kFrz] = m * v.x * v.z;
    Q[kFtt] = m * v.y * v.y; Q[kFtz] = m * v.y * v.z; Q[kFzz] = m * v.z * v.z;
    Q[kVol] = vol;
    Q[kSpeciesBase + 2 * sp] = vol;
    Q[kSpeciesBase + 2 * sp + 1] = 1.0;
    rz[2 * i] = e.r;
    rz[2 * i + 1] = p.x[i].z;
  }

  const double h = axes_.h;
  if (!kernel_.smooth()) {
    const double inv_h2 = kernel_.bins().weight();
    for (std::size_t i = 0; i < n; ++i) {
      const double fr = std::floor((rz[2 * i] - axes_.r0) / h), fz = std::floor((rz[2 * i + 1] - axes_.z0) / h);
      if (fr < 0 || fz < 0 || fr >= static_cast<double>(axes_.nr) || fz >= static_cast<double>(axes_.nz)) continue;
      const auto ir = static_cast<std::size_t>(fr), iz = static_cast<std::size_t>(fz);
      const double w = inv_h2 * inv_ar_[ir];
      double* A = &part_[axes_.index(ir, iz) * npc];
      const double* Q = &q[i * npc];
      for (std::size_t c = 0; c < npc; ++c) A[c] += w * Q[c];
    }
    return;
  }

  const double cut = kernel_.cutoff(), cut2 = cut * cut;
  const long nz = static_cast<long>(axes_.nz);
#pragma omp parallel for schedule(dynamic, 1)
  for (long iz = 0; iz < nz; ++iz) {
    const double zn = axes_.z(static_cast<std::size_t>(iz));
    for (std::size_t i = 0; i < n; ++i) {
      const double dz = zn - rz[2 * i + 1];
      if (!(std::abs(dz) < cut)) continue;
      const double ri = rz[2 * i], half = std::sqrt(cut2 - dz * dz);
      const Span sp = node_span(ri - half, ri + half, axes_.r0, h, axes_.nr);
      const double* Q = &q[i * npc];
      for (long ir = sp.lo; ir <= sp.hi; ++ir) {
        const double rn = axes_.r(static_cast<std::size_t>(ir)), dr = rn - ri;
        const double phi = kernel_.of_s2(dr * dr + dz * dz);
        if (phi == 0.0) continue;
        const double w = phi * inv_ar_[static_cast<std::size_t>(ir)];
        double* A = &part_[axes_.index(static_cast<std::size_t>(ir), static_cast<std::size_t>(iz)) * npc];
        for (std::size_t c = 0; c < npc; ++c) A[c] += w * Q[c];
      }
    }
  }
}

// f (x) l in the local basis at point P.
static void local_dyad(const Vec3& P, const Vec3& f, const Vec3& l, double T[9]) {
  const LocalBasis e(P);
  const Vec3 fl = e.to_local(f), ll = e.to_local(l);
  const double fa[3] = {fl.x, fl.y, fl.z}, la[3] = {ll.x, ll.y, ll.z};
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) T[3 * a + b] = fa[a] * la[b];
}

void CoarseGrainer::accumulate_contacts_smooth(const ContactSample& c) {
  const std::size_t nc = c.size();
  if (c.a.size() != nc || c.b.size() != nc) throw std::invalid_argument("coarse grainer: contact arrays of different sizes");
  const double h = axes_.h, cut = kernel_.cutoff(), cut2 = cut * cut;
  // The quadrature points of every branch, in (contact, point) order, each
  // with its (r, z), weight and f (x) l in its own local basis: computed once,
  // then each row picks the points within a cutoff of it.
  std::size_t np = 0;
  std::vector<std::size_t> first(nc + 1, 0);
  std::vector<int> order(nc);
  for (std::size_t j = 0; j < nc; ++j) {
    order[j] = branch_quadrature_points(norm(c.a[j] - c.b[j]));
    first[j] = np;
    np += static_cast<std::size_t>(order[j]);
  }
  std::vector<double> qr(np), qz(np), qw(np), qT(np * kCc);
#pragma omp parallel for schedule(static)
  for (long jl = 0; jl < static_cast<long>(nc); ++jl) {
    const auto j = static_cast<std::size_t>(jl);
    const Vec3 l = c.a[j] - c.b[j];
    std::size_t k = first[j];
    for (const auto& [t, wq] : gl_[static_cast<std::size_t>(order[j])]) {
      const Vec3 P = c.b[j] + t * l;
      qr[k] = std::sqrt(P.x * P.x + P.y * P.y);
      qz[k] = P.z;
      qw[k] = wq;
      local_dyad(P, c.force[j], l, &qT[k * kCc]);
      ++k;
    }
  }
  const long nz = static_cast<long>(axes_.nz);
#pragma omp parallel for schedule(dynamic, 1)
  for (long iz = 0; iz < nz; ++iz) {
    const double zn = axes_.z(static_cast<std::size_t>(iz));
    for (std::size_t k = 0; k < np; ++k) {
      const double dz = zn - qz[k];
      if (!(std::abs(dz) < cut)) continue;
      const double rq = qr[k], half = std::sqrt(cut2 - dz * dz);
      const Span sp = node_span(rq - half, rq + half, axes_.r0, h, axes_.nr);
      const double* T = &qT[k * kCc];
      for (long ir = sp.lo; ir <= sp.hi; ++ir) {
        const double rn = axes_.r(static_cast<std::size_t>(ir)), dr = rn - rq;
        const double phi = kernel_.of_s2(dr * dr + dz * dz);
        if (phi == 0.0) continue;
        const double w = qw[k] * phi * inv_ar_[static_cast<std::size_t>(ir)];
        double* A = &cont_[axes_.index(static_cast<std::size_t>(ir), static_cast<std::size_t>(iz)) * kCc];
        for (std::size_t m = 0; m < kCc; ++m) A[m] += w * T[m];
      }
    }
  }
}

// Heaviside: the kernel is constant inside a bin, so the line integral is the
// length fraction of the branch inside each bin, found exactly by cutting the
// segment where r(t) or z(t) crosses a bin edge (r^2(t) is quadratic in t).
// Only the local basis still varies inside a piece: 3-point Gauss-Legendre on
// each piece integrates that rotation to ~(piece angle)^6.
void CoarseGrainer::accumulate_contacts_bins(const ContactSample& c) {
  const std::size_t nc = c.size();
  if (c.a.size() != nc || c.b.size() != nc) throw std::invalid_argument("coarse grainer: contact arrays of different sizes");
  const double h = axes_.h, r0 = axes_.r0, z0 = axes_.z0;
  const double inv_h2 = kernel_.bins().weight();
  const auto& gl3 = gl_[3];
  std::vector<double> ts;
  for (std::size_t j = 0; j < nc; ++j) {
    const Vec3& b = c.b[j];
    const Vec3 l = c.a[j] - b;
    ts.assign({0.0, 1.0});
    const double A = l.x * l.x + l.y * l.y, B = b.x * l.x + b.y * l.y, C = b.x * b.x + b.y * b.y;
    const double ra = std::sqrt(c.a[j].x * c.a[j].x + c.a[j].y * c.a[j].y);
    double rlo = std::min(std::sqrt(C), ra), rhi = std::max(std::sqrt(C), ra);
    if (A > 0) {
      const double ts0 = -B / A;
      if (ts0 > 0 && ts0 < 1) rlo = std::sqrt(std::max(0.0, C - B * B / A));
      for (double k = std::ceil((rlo - r0) / h); r0 + k * h < rhi; k += 1) {
        const double e = r0 + k * h, disc = B * B - A * (C - e * e);
        if (disc < 0) continue;
        const double sq = std::sqrt(disc);
        for (double t : {(-B - sq) / A, (-B + sq) / A})
          if (t > 0 && t < 1) ts.push_back(t);
      }
    }
    if (l.z != 0) {
      const double zlo = std::min(b.z, c.a[j].z), zhi = std::max(b.z, c.a[j].z);
      for (double k = std::ceil((zlo - z0) / h); z0 + k * h < zhi; k += 1) {
        const double t = (z0 + k * h - b.z) / l.z;
        if (t > 0 && t < 1) ts.push_back(t);
      }
    }
    std::sort(ts.begin(), ts.end());
    for (std::size_t k = 0; k + 1 < ts.size(); ++k) {
      const double t0 = ts[k], t1 = ts[k + 1];
      if (!(t1 > t0)) continue;
      const Vec3 M = b + (0.5 * (t0 + t1)) * l;
      const double fr = std::floor((std::sqrt(M.x * M.x + M.y * M.y) - r0) / h), fz = std::floor((M.z - z0) / h);
      if (fr < 0 || fz < 0 || fr >= static_cast<double>(axes_.nr) || fz >= static_cast<double>(axes_.nz)) continue;
      const auto ir = static_cast<std::size_t>(fr), iz = static_cast<std::size_t>(fz);
      const double vol_w = inv_h2 * inv_ar_[ir];
      double* Acc = &cont_[axes_.index(ir, iz) * kCc];
      for (const auto& [t, wq] : gl3) {
        double T[9];
        local_dyad(b + (t0 + t * (t1 - t0)) * l, c.force[j], l, T);
        const double w = (t1 - t0) * wq * vol_w;
        for (std::size_t m = 0; m < kCc; ++m) Acc[m] += w * T[m];
      }
    }
  }
}

DataBundle CoarseGrainer::to_bundle() const {
  DataBundle b;
  b.attrs["kind"] = "shz.CoarseGrainer";
  b.attrs["version"] = "1";
  b.attrs["kernel"] = kernel_name(params_.kernel);
  b.f64["grid"] = {grid_.r_min, grid_.r_max, grid_.z_min, grid_.z_max, grid_.spacing, grid_.wedge_angle_rad};
  b.f64["params"] = {params_.width, params_.grid, params_.lambda_window_begin, params_.lambda_window_end, params_.z_top};
  b.f64["lambda_range"] = {lambda_first_, lambda_last_};
  b.i64["params_samples"] = {params_.samples};
  b.i64["samples"] = {samples_};
  b.i64["n_species"] = {n_species_};
  b.i64["shape"] = {static_cast<std::int64_t>(axes_.nz), static_cast<std::int64_t>(axes_.nr)};
  const std::size_t nn = axes_.nodes(), npc = pc();
  const std::vector<std::string> names = particle_channel_names(n_species_);
  for (std::size_t ch = 0; ch < npc; ++ch) {
    std::vector<double> v(nn);
    for (std::size_t n = 0; n < nn; ++n) v[n] = part_[n * npc + ch];
    b.f64["sum." + names[ch]] = std::move(v);
  }
  for (std::size_t ch = 0; ch < kCc; ++ch) {
    std::vector<double> v(nn);
    for (std::size_t n = 0; n < nn; ++n) v[n] = cont_[n * kCc + ch];
    b.f64[std::string("sum.contact_") + kContactNames[ch]] = std::move(v);
  }
  return b;
}

CoarseGrainer CoarseGrainer::from_bundle(const DataBundle& b) {
  if (b.attr("kind") != "shz.CoarseGrainer" || b.attr("version") != "1")
    throw std::runtime_error("data bundle is not a version-1 coarse-grainer state");
  const auto& g = b.doubles("grid");
  const auto& p = b.doubles("params");
  if (g.size() != 6 || p.size() != 5) throw std::runtime_error("coarse-grainer state: malformed settings");
  CgGrid grid{g[0], g[1], g[2], g[3], g[4], g[5]};
  AnalysisParams ap;
  ap.kernel = kernel_from_name(b.attr("kernel"));
  ap.width = p[0]; ap.grid = p[1]; ap.lambda_window_begin = p[2]; ap.lambda_window_end = p[3]; ap.z_top = p[4];
  ap.samples = static_cast<int>(b.ints("params_samples").at(0));
  CoarseGrainer cg(ap, grid, static_cast<int>(b.ints("n_species").at(0)));
  cg.samples_ = static_cast<long>(b.ints("samples").at(0));
  cg.lambda_first_ = b.doubles("lambda_range").at(0);
  cg.lambda_last_ = b.doubles("lambda_range").at(1);
  const std::size_t nn = cg.axes_.nodes(), npc = cg.pc();
  const std::vector<std::string> names = particle_channel_names(cg.n_species_);
  for (std::size_t c = 0; c < npc; ++c) {
    const auto& v = b.doubles("sum." + names[c]);
    if (v.size() != nn) throw std::runtime_error("coarse-grainer state: '" + names[c] + "' has the wrong size");
    for (std::size_t n = 0; n < nn; ++n) cg.part_[n * npc + c] = v[n];
  }
  for (std::size_t c = 0; c < kCc; ++c) {
    const auto& v = b.doubles(std::string("sum.contact_") + kContactNames[c]);
    if (v.size() != nn) throw std::runtime_error("coarse-grainer state: contact sum has the wrong size");
    for (std::size_t n = 0; n < nn; ++n) cg.cont_[n * kCc + c] = v[n];
  }
  return cg;
}

CgFields CoarseGrainer::finalize() const {
  CgFields F;
  F.nr = axes_.nr;
  F.nz = axes_.nz;
  for (std::size_t k = 0; k < F.nr; ++k) F.r.push_back(axes_.r(k));
  for (std::size_t l = 0; l < F.nz; ++l) F.z.push_back(axes_.z(l));
  F.spacing = axes_.h;
  F.wedge_angle = axes_.alpha;
  F.kernel = kernel_name(params_.kernel);
  F.kernel_width = params_.width;
  F.kernel_cutoff = kernel_.cutoff();
  F.kernel_axis_std = kernel_.axis_std();
  F.samples = samples_;
  F.lambda_first = lambda_first_;
  F.lambda_last = lambda_last_;

  const std::size_t nn = axes_.nodes(), npc = pc();
  const double inv_s = samples_ > 0 ? 1.0 / static_cast<double>(samples_) : 0.0;
  auto P = [&](std::size_t n, std::size_t ch) { return part_[n * npc + ch] * inv_s; };
  auto C = [&](std::size_t n, std::size_t ch) { return cont_[n * kCc + ch] * inv_s; };
  auto field = [&](auto&& fn) {
    std::vector<double> v(nn);
    for (std::size_t n = 0; n < nn; ++n) v[n] = fn(n);
    return v;
  };
  auto ratio = [](double a, double b) { return b > 0 ? a / b : kNaN; };
  auto r_of = [&](std::size_t n) { return axes_.r(n % axes_.nr); };

  F.set("density", "kg/m^3", field([&](std::size_t n) { return P(n, kMass); }));
  F.set("volume_fraction", "-", field([&](std::size_t n) { return P(n, kVol); }));
  for (int s = 0; s < n_species_; ++s)
    F.set("volume_fraction_" + species_letter(s), "-",
          field([&](std::size_t n) { return P(n, kSpeciesBase + 2 * s); }));
  for (int s = 0; s < n_species_; ++s)
    F.set("number_density_" + species_letter(s), "1/m^3",
          field([&](std::size_t n) { return P(n, kSpeciesBase + 2 * s + 1); }));
  F.set("momentum_r", "kg/(m^2 s)", field([&](std::size_t n) { return P(n, kPr); }));
  F.set("momentum_theta", "kg/(m^2 s)", field([&](std::size_t n) { return P(n, kPt); }));
  F.set("momentum_z", "kg/(m^2 s)", field([&](std::size_t n) { return P(n, kPz); }));
  F.set("V_r", "m/s", field([&](std::size_t n) { return ratio(P(n, kPr), P(n, kMass)); }));
  F.set("V_theta", "m/s", field([&](std::size_t n) { return ratio(P(n, kPt), P(n, kMass)); }));
  F.set("V_z", "m/s", field([&](std::size_t n) { return ratio(P(n, kPz), P(n, kMass)); }));
  // omega = L_z / I_z is exact for a rigid rotation at any kernel width;
  // V_theta / r is biased by ~ (kernel std / r)^2 (docs/analysis.md).
  const std::vector<double> omega = field([&](std::size_t n) { return ratio(P(n, kLz), P(n, kIz)); });
  F.set("omega", "rad/s", omega);
  F.set("omega_vtheta", "rad/s", field([&](std::size_t n) { return ratio(P(n, kPt), P(n, kMass)) / r_of(n); }));

  // gamma_dot = 1/2 sqrt((dv/dr - v/r)^2 + (dv/dz)^2) with v = omega r, i.e.
  // 1/2 r |grad omega|: the same expression, zero for a rigid rotation.
  // Centred differences inside, one-sided where a neighbour is off the grid or
  // holds no material.
  const std::size_t nr = axes_.nr, nz = axes_.nz;
  auto deriv = [&](std::size_t ir, std::size_t iz, bool along_r) -> double {
    const std::size_t n_here = along_r ? nr : nz, i = along_r ? ir : iz;
    if (n_here == 1) return 0.0;
    auto at = [&](std::size_t k) { return along_r ? omega[axes_.index(k, iz)] : omega[axes_.index(ir, k)]; };
    const double c = at(i);
    const double m = i > 0 ? at(i - 1) : kNaN, p = i + 1 < n_here ? at(i + 1) : kNaN;
    const double h = axes_.h;
    if (!std::isnan(m) && !std::isnan(p)) return (p - m) / (2 * h);
    if (!std::isnan(p) && !std::isnan(c)) return (p - c) / h;
    if (!std::isnan(m) && !std::isnan(c)) return (c - m) / h;
    return kNaN;
  };
  std::vector<double> gd(nn);
  for (std::size_t iz = 0; iz < nz; ++iz)
    for (std::size_t ir = 0; ir < nr; ++ir) {
      const std::size_t n = axes_.index(ir, iz);
      if (std::isnan(omega[n])) { gd[n] = kNaN; continue; }
      const double dr = deriv(ir, iz, true), dz = deriv(ir, iz, false);
      gd[n] = 0.5 * axes_.r(ir) * std::sqrt(dr * dr + dz * dz);
    }
  F.set("gamma_dot", "1/s", gd);

  // Tensors, symmetric parts, component order rr rt rz tt tz zz.
  static const char* sym[6] = {"rr", "rt", "rz", "tt", "tz", "zz"};
  static const int ia[6] = {0, 0, 0, 1, 1, 2}, ib[6] = {0, 1, 2, 1, 2, 2};
  static const std::size_t flux_ch[6] = {kFrr, kFrt, kFrz, kFtt, kFtz, kFzz};
  std::vector<std::vector<double>> sc(6, std::vector<double>(nn)), sk(6, std::vector<double>(nn));
  for (std::size_t n = 0; n < nn; ++n) {
    const double rho = P(n, kMass), p[3] = {P(n, kPr), P(n, kPt), P(n, kPz)};
    for (int k = 0; k < 6; ++k) {
      sc[k][n] = 0.5 * (C(n, 3 * ia[k] + ib[k]) + C(n, 3 * ib[k] + ia[k]));
      // momentum flux - rho V V, written with p = rho V so it stays finite.
      sk[k][n] = P(n, flux_ch[k]) - (rho > 0 ? p[ia[k]] * p[ib[k]] / rho : 0.0);
    }
  }
  for (int k = 0; k < 6; ++k) F.set(std::string("sigma_contact_") + sym[k], "Pa", sc[k]);
  for (int k = 0; k < 6; ++k) F.set(std::string("sigma_kinetic_") + sym[k], "Pa", sk[k]);
  std::vector<std::vector<double>> st(6, std::vector<double>(nn));
  for (int k = 0; k < 6; ++k)
    for (std::size_t n = 0; n < nn; ++n) st[k][n] = sc[k][n] + sk[k][n];
  for (int k = 0; k < 6; ++k) F.set(std::string("sigma_") + sym[k], "Pa", st[k]);
  F.set("P", "Pa", field([&](std::size_t n) { return (st[0][n] + st[3][n] + st[5][n]) / 3.0; }));
  F.set("tau", "Pa", field([&](std::size_t n) { return std::sqrt(st[1][n] * st[1][n] + st[4][n] * st[4][n]); }));

  // Mean particle volume = total volume / total number, both from the grid.
  double vsum = 0, nsum = 0;
  for (std::size_t n = 0; n < nn; ++n) {
    const double dv = axes_.node_volume(n % nr);
    vsum += P(n, kVol) * dv;
    for (int s = 0; s < n_species_; ++s) nsum += P(n, kSpeciesBase + 2 * s + 1) * dv;
  }
  F.mean_diameter = nsum > 0 ? std::cbrt(6 * vsum / (kPi * nsum)) : kNaN;
  return F;
}

}  // namespace shz
