#pragma once
// A sequence of equal averaging windows over the shear displacement lambda,
// each summarised when its last sample is in (docs/analysis.md, "Windows").
// Two uses: the blocks of the main window (error bars) and the
// lambda-resolved series from the start of shearing (steady state).
//
// Sample k is due at lambda_k = begin + (k + 1/2) span / span_samples, the
// expression of sample_schedule.hpp, so the blocks of [a, b] with N samples
// (begin a, span b - a, span_samples N) take exactly the main window's
// samples. Window j holds samples [j n, (j + 1) n). The schedule depends only
// on the samples taken, which the checkpointed state holds.
#include <vector>

#include "analysis/coarse_grainer.hpp"
#include "analysis/window_summary.hpp"
#include "core/data_bundle.hpp"

namespace shz {

struct WindowPlan {
  double begin = 0;            // [rad]
  double span = 0;             // [rad], with span_samples: the sample spacing
  long span_samples = 0;
  int samples_per_window = 0;  // n
  long max_windows = -1;       // windows after which the series is done; < 0: none
};

class WindowSeries {
 public:
  // `cg_params` and `grid`: the coarse-graining of every window (their
  // lambda_window and samples are replaced by each window's own).
  // keep_profiles: keep every height's fit of each window, not only the headline.
  WindowSeries(const WindowPlan& plan, const AnalysisParams& cg_params, const CgGrid& grid, const BandGeometry& g,
               bool keep_profiles, int n_species = 2);

  bool done() const;
  double next_lambda() const;         // +inf when done
  bool due(double lambda) const { return !done() && lambda >= next_lambda(); }
  // Adds a sample; when it completes a window, summarises it (then due() is
  // false until the next window's first sample) and returns true.
  bool accumulate(const Snapshot& s);
  const std::vector<WindowSummary>& windows() const { return done_; }
  const WindowPlan& plan() const { return plan_; }
  double window_begin(long j) const;  // planned bounds of window j [rad]
  double window_end(long j) const;

  DataBundle to_bundle() const;
  static WindowSeries from_bundle(const DataBundle& b);

 private:
  double lambda_of(long k) const;

  WindowPlan plan_;
  BandGeometry geom_;
  double z_top_param_ = -1;
  bool keep_profiles_ = false;
  CoarseGrainer cg_;
  long taken_ = 0;  // samples taken, all windows
  double sum_r_[2] = {0, 0}, sum_z_[2] = {0, 0};
  long with_species_[2] = {0, 0};  // samples of this window in which the species was present
  std::vector<WindowSummary> done_;
};

// One row per window: lambda_begin[rad],lambda_end[rad],samples,z_top[m],
// z_top_fallback,W[m],W_err[m],R_c[m],R_c_err[m],r2,band_valid,mu,mu_err,
// mu_n_points,mean_r_A[m],mean_z_A[m],mean_r_B[m],mean_z_B[m].
std::string window_rows_csv(const std::vector<WindowSummary>& w);
// window,z[m],R_c[m],R_c_err[m],W[m],W_err[m],r2,valid: every height of every window.
std::string window_profiles_csv(const std::vector<WindowSummary>& w);

}  // namespace shz
