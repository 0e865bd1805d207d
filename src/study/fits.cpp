#include "study/fits.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_fit.h>

#include <cmath>
#include <limits>

namespace shz::study {

std::string mu_model(const std::string& material_case) {
  return material_case == "E_real_mu_soft" || material_case == "E_real_mu_hard" ? "linear" : "quadratic";
}

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& err) {
  LineFit f;
  std::vector<double> xs, ys, es;
  bool all_err = true;
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
    xs.push_back(x[i]);
    ys.push_back(y[i]);
    const double e = i < err.size() ? err[i] : std::numeric_limits<double>::quiet_NaN();
    es.push_back(e);
    if (!(std::isfinite(e) && e > 0)) all_err = false;
  }
  f.n = static_cast<int>(xs.size());
  f.dof = f.n - 2;
  if (f.n < 2) {
    f.note = "fewer than 2 points";
    return f;
  }
  bool distinct = false;
  for (double v : xs) distinct |= v != xs[0];
  if (!distinct) {
    f.note = "all points at the same X";
    return f;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double c00 = 0, c01 = 0, c11 = 0;
  gsl_error_handler_t* old = gsl_set_error_handler_off();
  int rc;
  if (all_err) {
    std::vector<double> w(es.size());
    for (std::size_t i = 0; i < es.size(); ++i) w[i] = 1.0 / (es[i] * es[i]);
    rc = gsl_fit_wlinear(xs.data(), 1, w.data(), 1, ys.data(), 1, xs.size(), &f.c0, &f.c1, &c00, &c01, &c11, &f.chi2);
    f.weighted = true;
    if (f.dof > 0 && f.chi2 / f.dof > 1) f.scale = f.chi2 / f.dof;
  } else {
    rc = gsl_fit_linear(xs.data(), 1, ys.data(), 1, xs.size(), &f.c0, &f.c1, &c00, &c01, &c11, &f.chi2);
    f.note = "unweighted (not every point has a finite error)";
    if (f.dof < 1) c00 = c01 = c11 = nan;  // no residual degree of freedom for the errors
  }
  gsl_set_error_handler(old);
  if (rc != GSL_SUCCESS) {
    f.note = std::string("GSL: ") + gsl_strerror(rc);
    return f;
  }
  f.ok = true;
  f.c0_err = std::sqrt(c00 * f.scale);
  f.c1_err = std::sqrt(c11 * f.scale);
  f.cov01 = c01 * f.scale;
  return f;
}

}  // namespace shz::study
