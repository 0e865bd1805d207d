#include "run/analysis_outputs.hpp"

#include <cmath>

#include "analysis/block_statistics.hpp"
#include "analysis/cg_grid.hpp"
#include "analysis/friction_fit.hpp"
#include "analysis/kernel.hpp"
#include "analysis/segregation.hpp"
#include "analysis/shear_band_fit.hpp"
#include "analysis/window_series.hpp"
#include "io/atomic_file.hpp"
#include "io/bundle_h5.hpp"

namespace shz::run {

namespace {
// JSON has no NaN: failed fits are written as null.
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json mean_error_json(const MeanError& m) {
  return {{"mean", num(m.mean)}, {"err", num(m.err)}, {"sd", num(m.sd)}, {"n", m.n}};
}

std::string z_top_rule(const AnalysisParams& a, const HeadlineHeight& h) {
  if (a.z_top < 0) return "0.8 H (analysis.z_top = auto)";
  if (h.fallback) return "0.8 H (the bed is too shallow for analysis.z_top)";
  return "analysis.z_top";
}

// The blocks' statistics for results.json: per quantity the mean, standard
// error, standard deviation and count of the block values, and their lag-1
// autocorrelation (near 0 when the blocks are independent).
nlohmann::json block_statistics_json(const std::vector<WindowSummary>& blocks, double lambda_a, double lambda_b) {
  std::vector<double> W, Rc, mu, rA, zA, rB, zB, dr, dz;
  for (const WindowSummary& b : blocks) {
    W.push_back(b.band.top.valid ? b.band.top.W : kFitNaN);
    Rc.push_back(b.band.top.valid ? b.band.top.R_c : kFitNaN);
    mu.push_back(b.mu);
    rA.push_back(b.mean_r[0]);
    zA.push_back(b.mean_z[0]);
    rB.push_back(b.mean_r[1]);
    zB.push_back(b.mean_z[1]);
    dr.push_back(b.mean_r[0] - b.mean_r[1]);
    dz.push_back(b.mean_z[0] - b.mean_z[1]);
  }
  nlohmann::json j;
  j["count"] = blocks.size();
  j["lambda_window"] = {lambda_a, lambda_b};
  j["W"] = mean_error_json(mean_error(W));
  j["R_c"] = mean_error_json(mean_error(Rc));
  j["mu"] = mean_error_json(mean_error(mu));
  j["mean_r_A"] = mean_error_json(mean_error(rA));
  j["mean_z_A"] = mean_error_json(mean_error(zA));
  j["mean_r_B"] = mean_error_json(mean_error(rB));
  j["mean_z_B"] = mean_error_json(mean_error(zB));
  j["r_A_minus_r_B"] = mean_error_json(mean_error(dr));
  j["z_A_minus_z_B"] = mean_error_json(mean_error(dz));
  j["lag1"] = {{"W", num(lag1_autocorrelation(W))}, {"R_c", num(lag1_autocorrelation(Rc))},
               {"mu", num(lag1_autocorrelation(mu))}};
  return j;
}
}  // namespace

CgGrid analysis_grid(const AnalysisParams& a, const AnalysisContext& c, double wedge_angle_rad) {
  return cell_grid(c.inner_radius, c.outer_radius, c.filling_height, wedge_angle_rad, a);
}

BandGeometry band_geometry(const AnalysisContext& c) {
  return {c.omega, c.filling_height, c.split_radius, c.outer_radius};
}

nlohmann::json write_analysis_outputs(const io::RunDirectory& dir, const CoarseGrainer& cg, const AnalysisContext& c,
                                      const ParticleSample& final_particles,
                                      const std::vector<WindowSummary>& blocks) {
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
  const WindowSummary w = summarize_fields(f, band_geometry(c), a.z_top);
  const ShearBandRow& top = w.band.top;
  io::write_file_atomic(dir.path("fields.csv"), fields_csv(f));
  io::write_bundle_h5(dir.path("fields.h5"), f.to_bundle());
  io::write_file_atomic(dir.path("profile.csv"), profile_csv(w.band));
  j["shear_band"] = {{"z_top", w.z_top.z}, {"z_top_rule", z_top_rule(a, w.z_top)}, {"R_c", num(top.R_c)},
                     {"R_c_err", num(top.R_c_err)}, {"W", num(top.W)}, {"W_err", num(top.W_err)},
                     {"r2", num(top.r2)}, {"valid", top.valid}};
  j["friction"] = {{"mu", num(w.mu)}, {"mu_err", num(w.mu_err)}, {"n_points", w.mu_points}};
  if (!blocks.empty()) {
    io::write_file_atomic(dir.path("blocks.csv"), window_rows_csv(blocks));
    io::write_file_atomic(dir.path("block_profiles.csv"), window_profiles_csv(blocks));
    const nlohmann::json bj = block_statistics_json(blocks, a.lambda_window_begin, a.lambda_window_end);
    j["blocks"] = bj;
    // The window's own values carry the blocks' standard error (a time
    // average over B nearly independent blocks): docs/analysis.md, "Error bars".
    j["shear_band"]["W_block_err"] = bj["W"]["err"];
    j["shear_band"]["R_c_block_err"] = bj["R_c"]["err"];
    j["friction"]["mu_block_err"] = bj["mu"]["err"];
  }
  return j;
}

}  // namespace shz::run
