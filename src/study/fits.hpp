#pragma once
// The study-level fits of SPEC §7 (paper §7): y = c0 + c1 f(X) by weighted
// linear least squares (GSL), f(X) = X^2 for the real case and the
// E_soft/E_hard cases (mu = mu_0 + a X^2), f(X) = X for the E_real cases.
#include <string>
#include <vector>

namespace shz::study {

struct LineFit {
  bool ok = false;
  std::string note;          // why not ok, or what was done ("unweighted: ...")
  double c0 = 0, c1 = 0;     // intercept and slope in f
  double c0_err = 0, c1_err = 0, cov01 = 0;  // standard errors and covariance
  double chi2 = 0;           // weighted (or plain) sum of squared residuals
  int n = 0, dof = 0;
  bool weighted = false;
  double scale = 1;          // factor applied to the covariance: max(1, chi2/dof) when weighted
};

// Fits y = c0 + c1 x over the points with finite x and y. Weighted by
// 1/err^2 when every used point has a finite err > 0, else unweighted.
// Weighted errors come from the weights and are scaled by sqrt(chi2/dof)
// when that exceeds 1 (scatter beyond the error bars); unweighted errors come
// from the residuals (dof >= 1 needed, else NaN). Fewer than 2 points: !ok.
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& err);

// The fit model of a material case: "quadratic" (mu_0 + a X^2) or "linear".
std::string mu_model(const std::string& material_case);

}  // namespace shz::study
