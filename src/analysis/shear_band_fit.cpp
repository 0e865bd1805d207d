#include "analysis/shear_band_fit.hpp"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_math.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "core/csv.hpp"

namespace shz {

namespace {

struct FitData {
  const std::vector<double>* x;  // r / scale
  const std::vector<double>* y;
};

int erf_f(const gsl_vector* p, void* data, gsl_vector* f) {
  const auto* d = static_cast<const FitData*>(data);
  const double rc = gsl_vector_get(p, 0), w = gsl_vector_get(p, 1);
  for (std::size_t i = 0; i < d->x->size(); ++i)
    gsl_vector_set(f, i, 0.5 - 0.5 * std::erf(((*d->x)[i] - rc) / w) - (*d->y)[i]);
  return GSL_SUCCESS;
}

// d/dRc [-erf(u)/2] = e^{-u^2}/(sqrt(pi) W), d/dW = u e^{-u^2}/(sqrt(pi) W), u = (r - Rc)/W.
int erf_df(const gsl_vector* p, void* data, gsl_matrix* J) {
  const auto* d = static_cast<const FitData*>(data);
  const double rc = gsl_vector_get(p, 0), w = gsl_vector_get(p, 1);
  for (std::size_t i = 0; i < d->x->size(); ++i) {
    const double u = ((*d->x)[i] - rc) / w, g = std::exp(-u * u) / (std::sqrt(M_PI) * w);
    gsl_matrix_set(J, i, 0, g);
    gsl_matrix_set(J, i, 1, u * g);
  }
  return GSL_SUCCESS;
}

// GSL's default handler aborts the process on a singular step; a failed fit
// must instead come back as ok = false. Restored on scope exit (fits run on
// one thread at a time).
struct GslHandlerOff {
  gsl_error_handler_t* old = gsl_set_error_handler_off();
  ~GslHandlerOff() { gsl_set_error_handler(old); }
};

// Radius where y falls through `level` scanning outward (linear
// interpolation), NaN if it never does.
double crossing(const std::vector<double>& r, const std::vector<double>& y, double level) {
  for (std::size_t i = 0; i + 1 < r.size(); ++i)
    if (y[i] >= level && y[i + 1] < level) return r[i] + (y[i] - level) / (y[i] - y[i + 1]) * (r[i + 1] - r[i]);
  return std::nan("");
}

ErfFit fit_row(const std::vector<double>& r, const std::vector<double>& y, double split_radius, double spacing) {
  double rc = crossing(r, y, 0.5);
  if (!std::isfinite(rc)) rc = split_radius;
  // erf((r - Rc)/W) = -+1/2 at u = -+0.4769: the 3/4 and 1/4 levels are 0.9539 W apart.
  double w = (crossing(r, y, 0.25) - crossing(r, y, 0.75)) / 0.9539;
  if (!(w > 0)) w = std::max(4 * spacing, 0.1 * split_radius);
  return fit_erf(r, y, rc, w);
}

}  // namespace

ErfFit fit_erf(const std::vector<double>& r_in, const std::vector<double>& y_in, double Rc_guess, double W_guess) {
  ErfFit out;
  if (r_in.size() != y_in.size()) return out;
  // Fit in units of the width guess so both parameters are O(1) for the
  // trust-region scaling and the convergence tolerances.
  const double scale = std::abs(W_guess) > 0 ? std::abs(W_guess) : 1.0;
  std::vector<double> x, y;
  for (std::size_t i = 0; i < r_in.size(); ++i)
    if (std::isfinite(r_in[i]) && std::isfinite(y_in[i])) { x.push_back(r_in[i] / scale); y.push_back(y_in[i]); }
  const std::size_t n = x.size(), p = 2;
  out.n_points = static_cast<int>(n);
  if (n < 4 || !std::isfinite(Rc_guess)) return out;

  GslHandlerOff handler_off;
  FitData data{&x, &y};
  gsl_multifit_nlinear_fdf fdf;
  fdf.f = erf_f;
  fdf.df = erf_df;
  fdf.fvv = nullptr;
  fdf.n = n;
  fdf.p = p;
  fdf.params = &data;
  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
  std::unique_ptr<gsl_multifit_nlinear_workspace, void (*)(gsl_multifit_nlinear_workspace*)> ws(
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, n, p), gsl_multifit_nlinear_free);
  if (!ws) return out;
  double x0[2] = {Rc_guess / scale, std::abs(W_guess) > 0 ? 1.0 : 0.1};
  gsl_vector_view x0v = gsl_vector_view_array(x0, 2);
  if (gsl_multifit_nlinear_init(&x0v.vector, &fdf, ws.get()) != GSL_SUCCESS) return out;
  int info = 0;
  const int status = gsl_multifit_nlinear_driver(200, 1e-12, 1e-12, 0.0, nullptr, nullptr, &info, ws.get());
  if (status != GSL_SUCCESS) return out;

  const gsl_vector* sol = gsl_multifit_nlinear_position(ws.get());
  const gsl_vector* res = gsl_multifit_nlinear_residual(ws.get());
  gsl_matrix* J = gsl_multifit_nlinear_jac(ws.get());
  std::unique_ptr<gsl_matrix, void (*)(gsl_matrix*)> cov(gsl_matrix_alloc(p, p), gsl_matrix_free);
  if (gsl_multifit_nlinear_covar(J, 0.0, cov.get()) != GSL_SUCCESS) return out;
  double chi2 = 0;
  gsl_blas_ddot(res, res, &chi2);
  const double s2 = chi2 / static_cast<double>(n - p);

  double ymean = 0;
  for (double v : y) ymean += v;
  ymean /= static_cast<double>(n);
  double sst = 0;
  for (double v : y) sst += (v - ymean) * (v - ymean);

  out.R_c = gsl_vector_get(sol, 0) * scale;
  out.W = gsl_vector_get(sol, 1) * scale;
  out.R_c_err = std::sqrt(gsl_matrix_get(cov.get(), 0, 0) * s2) * scale;
  out.W_err = std::sqrt(gsl_matrix_get(cov.get(), 1, 1) * s2) * scale;
  out.r2 = sst > 0 ? 1 - chi2 / sst : std::nan("");
  const double rmin = *std::min_element(x.begin(), x.end()) * scale, rmax = *std::max_element(x.begin(), x.end()) * scale;
  out.ok = std::isfinite(out.R_c) && std::isfinite(out.W) && std::isfinite(out.R_c_err) && std::isfinite(out.W_err) &&
           out.W > 0 && out.R_c >= rmin && out.R_c <= rmax;
  return out;
}

ShearBandProfile fit_shear_band(const CgFields& f, double omega_o, double H, double z_top, double split_radius,
                                const ShearBandOptions& opt) {
  ShearBandProfile out;
  const auto& omega = f.at("omega");
  const auto& rho = f.at("density");
  double d = f.mean_diameter;
  if (!std::isfinite(d)) d = f.kernel_cutoff;
  const double floor_ex = opt.floor_exclusion >= 0 ? opt.floor_exclusion : 2 * d;
  const double surf_ex = opt.surface_exclusion >= 0 ? opt.surface_exclusion : std::max(f.kernel_axis_std, 0.5 * f.spacing);
  out.z_min_valid = floor_ex;
  out.z_max_valid = H - surf_ex;
  const bool in_window_ok = out.z_max_valid > out.z_min_valid;

  // One height's profile, from row values (already interpolated for z_top).
  auto fit_profile = [&](double z, const std::vector<double>& om, const std::vector<double>& de) {
    ShearBandRow row;
    row.z = z;
    double dmax = 0;
    for (double v : de)
      if (std::isfinite(v)) dmax = std::max(dmax, v);
    std::vector<double> r, y;
    for (std::size_t ir = 0; ir < f.nr; ++ir)
      if (std::isfinite(om[ir]) && dmax > 0 && de[ir] >= opt.min_density_fraction * dmax) {
        r.push_back(f.r[ir]);
        y.push_back(om[ir] / omega_o);
      }
    const ErfFit fit = fit_row(r, y, split_radius, f.spacing);
    row.R_c = fit.R_c; row.R_c_err = fit.R_c_err; row.W = fit.W; row.W_err = fit.W_err; row.r2 = fit.r2;
    row.n_points = fit.n_points;
    row.valid = in_window_ok && z >= out.z_min_valid && z <= out.z_max_valid && fit.ok && fit.r2 >= opt.min_r2;
    return row;
  };

  std::vector<double> om(f.nr), de(f.nr);
  for (std::size_t iz = 0; iz < f.nz; ++iz) {
    for (std::size_t ir = 0; ir < f.nr; ++ir) { om[ir] = omega[f.index(ir, iz)]; de[ir] = rho[f.index(ir, iz)]; }
    out.rows.push_back(fit_profile(f.z[iz], om, de));
  }

  if (z_top < 0) z_top = 0.8 * H;
  if (f.nz > 0) {
    std::size_t i0 = 0;
    double t = 0;
    if (z_top >= f.z.back()) { i0 = f.nz - 1; }
    else if (z_top > f.z.front()) {
      i0 = static_cast<std::size_t>(std::floor((z_top - f.z.front()) / f.spacing));
      i0 = std::min(i0, f.nz - 2);
      t = (z_top - f.z[i0]) / f.spacing;
    }
    for (std::size_t ir = 0; ir < f.nr; ++ir) {
      const std::size_t a = f.index(ir, i0), b = t > 0 ? f.index(ir, i0 + 1) : a;
      om[ir] = (1 - t) * omega[a] + t * omega[b];
      de[ir] = (1 - t) * rho[a] + t * rho[b];
    }
    out.top = fit_profile(z_top, om, de);
  }
  return out;
}

std::string profile_csv(const ShearBandProfile& p) {
  csv::Table t;
  t.row({"z[m]", "R_c[m]", "R_c_err[m]", "W[m]", "W_err[m]", "r2", "valid"});
  for (const auto& r : p.rows) {
    for (double v : {r.z, r.R_c, r.R_c_err, r.W, r.W_err, r.r2}) t.num(v);
    t.integer(r.valid ? 1 : 0).end_row();
  }
  return t.take();
}

}  // namespace shz
