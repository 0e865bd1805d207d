#include "cli/analysis_outputs.hpp"

#include <cmath>

#include "analysis/cg_grid.hpp"
#include "analysis/friction_fit.hpp"
#include "analysis/kernel.hpp"
#include "analysis/segregation.hpp"
#include "analysis/shear_band_fit.hpp"
#include "io/atomic_file.hpp"
#include "io/bundle_h5.hpp"

namespace shz::cli {

namespace {
// JSON has no NaN: failed fits are written as null.
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
}  // namespace

CgGrid analysis_grid(const AnalysisParams& a, const AnalysisContext& c, double wedge_angle_rad) {
  return cell_grid(c.inner_radius, c.outer_radius, c.filling_height, wedge_angle_rad, a);
}

nlohmann::json write_analysis_outputs(const io::RunDirectory& dir, const CoarseGrainer& cg, const AnalysisContext& c,
                                      const ParticleSample& final_particles) {
  nlohmann::json j;
  const AnalysisParams& a = cg.params();
  j["analysis"] = {{"kernel", kernel_name(a.kernel)}, {"width", a.width}, {"grid", a.grid},
                   {"lambda_window", {a.lambda_window_begin, a.lambda_window_end}}, {"samples", cg.samples()}};
  SegregationBins bins;
  bins.r_min = c.inner_radius;
  bins.r_max = c.outer_radius;
  bins.z_max = std::max(c.filling_height, 1e-3) * 1.25;
  const Segregation seg = segregation(final_particles, bins);
  io::write_file_atomic(dir.path("segregation.csv"), segregation_csv(seg));
  nlohmann::json sj;
  const auto means = species_means(final_particles);
  const char* names[] = {"A", "B"};
  for (std::size_t k = 0; k < means.size() && k < 2; ++k)
    sj[names[k]] = {{"count", means[k].count}, {"mean_r", num(means[k].mean_r)}, {"mean_z", num(means[k].mean_z)}};
  j["segregation"] = sj;
  if (cg.samples() == 0) {
    j["shear_band"] = nullptr;
    j["friction"] = nullptr;
    return j;
  }
  CgFields f = cg.finalize();
  const double z_top = a.z_top > 0 ? a.z_top : 0.8 * c.filling_height;
  const ShearBandProfile prof = fit_shear_band(f, c.omega, c.filling_height, z_top, c.split_radius);
  const FrictionFit fr = fit_friction(f, c.filling_height, c.outer_radius);
  mark_friction_selection(f, fr);
  io::write_file_atomic(dir.path("fields.csv"), fields_csv(f));
  io::write_bundle_h5(dir.path("fields.h5"), f.to_bundle());
  io::write_file_atomic(dir.path("profile.csv"), profile_csv(prof));
  j["shear_band"] = {{"z_top", z_top}, {"R_c", num(prof.top.R_c)}, {"R_c_err", num(prof.top.R_c_err)},
                     {"W", num(prof.top.W)}, {"W_err", num(prof.top.W_err)}, {"r2", num(prof.top.r2)},
                     {"valid", prof.top.valid}};
  j["friction"] = {{"mu", num(fr.mu)}, {"mu_err", num(fr.mu_err)}, {"n_points", fr.n_points}};
  return j;
}

}  // namespace shz::cli
