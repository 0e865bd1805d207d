#include "analysis/window_summary.hpp"

namespace shz {

HeadlineHeight headline_height(double z_top_param, double filling_height, double kernel_axis_std) {
  const double auto_z = 0.8 * filling_height;
  if (z_top_param < 0) return {auto_z, false};
  // fit_shear_band marks rows above H - s invalid: a fixed height there
  // would give no headline, so the bed is too shallow for it.
  if (z_top_param > filling_height - kernel_axis_std) return {auto_z, true};
  return {z_top_param, false};
}

WindowSummary summarize_fields(CgFields& f, const BandGeometry& g, double z_top_param) {
  WindowSummary s;
  s.samples = f.samples;
  s.lambda_begin = f.lambda_first;
  s.lambda_end = f.lambda_last;
  s.z_top = headline_height(z_top_param, g.filling_height, f.kernel_axis_std);
  s.band = fit_shear_band(f, g.omega, g.filling_height, s.z_top.z, g.split_radius);
  const FrictionFit fr = fit_friction(f, g.filling_height, g.outer_radius);
  mark_friction_selection(f, fr);
  s.mu = fr.mu;
  s.mu_err = fr.mu_err;
  s.mu_points = fr.n_points;
  return s;
}

}  // namespace shz
