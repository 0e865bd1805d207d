#include "analysis/window_series.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "analysis/segregation.hpp"
#include "core/csv.hpp"

namespace shz {

namespace {

AnalysisParams window_params(AnalysisParams p, const WindowPlan& plan) {
  p.samples = plan.samples_per_window;
  p.lambda_window_begin = plan.begin;
  p.lambda_window_end = plan.begin + plan.span;
  return p;
}

void check(const WindowPlan& p) {
  if (!(p.span > 0) || p.span_samples < 1 || p.samples_per_window < 1 || p.max_windows == 0)
    throw std::invalid_argument("window series: need span > 0, span_samples >= 1, samples_per_window >= 1, "
                                "max_windows != 0");
}

// Bundle layout of one summary: kHead numbers, then kRow per profile row.
constexpr std::size_t kHead = 24, kRow = 8;

void put_row(std::vector<double>& v, const ShearBandRow& r) {
  v.insert(v.end(), {r.z, r.R_c, r.R_c_err, r.W, r.W_err, r.r2, r.valid ? 1.0 : 0.0, static_cast<double>(r.n_points)});
}
ShearBandRow get_row(const double* d) {
  ShearBandRow r;
  r.z = d[0];
  r.R_c = d[1];
  r.R_c_err = d[2];
  r.W = d[3];
  r.W_err = d[4];
  r.r2 = d[5];
  r.valid = d[6] != 0;
  r.n_points = static_cast<int>(d[7]);
  return r;
}

}  // namespace

WindowSeries::WindowSeries(const WindowPlan& plan, const AnalysisParams& cg_params, const CgGrid& grid,
                           const BandGeometry& g, bool keep_profiles, int n_species)
    : plan_(plan), geom_(g), z_top_param_(cg_params.z_top), keep_profiles_(keep_profiles),
      cg_(window_params(cg_params, plan), grid, n_species) {
  check(plan);
}

double WindowSeries::lambda_of(long k) const {
  return plan_.begin + (static_cast<double>(k) + 0.5) * plan_.span / static_cast<double>(plan_.span_samples);
}
double WindowSeries::window_begin(long j) const {
  return plan_.begin + static_cast<double>(j * plan_.samples_per_window) * plan_.span /
                           static_cast<double>(plan_.span_samples);
}
double WindowSeries::window_end(long j) const { return window_begin(j + 1); }

bool WindowSeries::done() const {
  return plan_.max_windows > 0 && static_cast<long>(done_.size()) >= plan_.max_windows;
}

double WindowSeries::next_lambda() const {
  return done() ? std::numeric_limits<double>::infinity() : lambda_of(taken_);
}

bool WindowSeries::accumulate(const Snapshot& s) {
  if (done()) return false;
  cg_.accumulate(s);
  const std::vector<SpeciesMeans> m = species_means(s.particles);
  for (std::size_t k = 0; k < 2 && k < m.size(); ++k)
    if (m[k].count > 0) {
      sum_r_[k] += m[k].mean_r;
      sum_z_[k] += m[k].mean_z;
      ++with_species_[k];
    }
  ++taken_;
  if (cg_.samples() < plan_.samples_per_window) return false;
  CgFields f = cg_.finalize();
  WindowSummary w = summarize_fields(f, geom_, z_top_param_);
  const long j = static_cast<long>(done_.size());
  w.lambda_begin = window_begin(j);
  w.lambda_end = window_end(j);
  for (int k = 0; k < 2; ++k) {
    const double n = static_cast<double>(with_species_[k]);
    w.mean_r[k] = with_species_[k] > 0 ? sum_r_[k] / n : kFitNaN;
    w.mean_z[k] = with_species_[k] > 0 ? sum_z_[k] / n : kFitNaN;
    sum_r_[k] = sum_z_[k] = 0;
    with_species_[k] = 0;
  }
  if (!keep_profiles_) w.band.rows.clear();
  done_.push_back(std::move(w));
  cg_ = CoarseGrainer(cg_.params(), cg_.grid(), cg_.species_count());
  return true;
}

DataBundle WindowSeries::to_bundle() const {
  DataBundle b = cg_.to_bundle();
  b.attrs["series/kind"] = "shz.WindowSeries";
  b.f64["series/plan_span"] = {plan_.begin, plan_.span};
  b.i64["series/plan"] = {plan_.span_samples, plan_.samples_per_window, plan_.max_windows, keep_profiles_ ? 1 : 0,
                          taken_, with_species_[0], with_species_[1]};
  b.f64["series/geometry"] = {geom_.omega, geom_.filling_height, geom_.split_radius, geom_.outer_radius, z_top_param_};
  b.f64["series/species_sums"] = {sum_r_[0], sum_r_[1], sum_z_[0], sum_z_[1]};
  std::vector<double> rows;
  std::vector<std::int64_t> sizes;
  for (const WindowSummary& w : done_) {
    rows.insert(rows.end(), {w.lambda_begin, w.lambda_end, static_cast<double>(w.samples), w.z_top.z,
                             w.z_top.fallback ? 1.0 : 0.0, w.mu, w.mu_err, static_cast<double>(w.mu_points),
                             w.mean_r[0], w.mean_r[1], w.mean_z[0], w.mean_z[1], w.band.z_min_valid,
                             w.band.z_max_valid, 0, 0});
    put_row(rows, w.band.top);
    for (const ShearBandRow& r : w.band.rows) put_row(rows, r);
    sizes.push_back(static_cast<std::int64_t>(w.band.rows.size()));
  }
  b.f64["series/windows"] = rows;
  b.i64["series/profile_rows"] = sizes;
  return b;
}

WindowSeries WindowSeries::from_bundle(const DataBundle& b) {
  const auto& pf = b.doubles("series/plan_span");
  const auto& pi = b.ints("series/plan");
  const auto& g = b.doubles("series/geometry");
  const auto& ss = b.doubles("series/species_sums");
  if (pf.size() < 2 || pi.size() < 7 || g.size() < 5 || ss.size() < 4)
    throw std::runtime_error("window series: bundle incomplete");
  WindowPlan plan{pf[0], pf[1], pi[0], static_cast<int>(pi[1]), pi[2]};
  CoarseGrainer cg = CoarseGrainer::from_bundle(b);
  WindowSeries s(plan, cg.params(), cg.grid(), BandGeometry{g[0], g[1], g[2], g[3]}, pi[3] != 0, cg.species_count());
  s.z_top_param_ = g[4];
  s.cg_ = std::move(cg);
  s.taken_ = pi[4];
  s.with_species_[0] = pi[5];
  s.with_species_[1] = pi[6];
  s.sum_r_[0] = ss[0];
  s.sum_r_[1] = ss[1];
  s.sum_z_[0] = ss[2];
  s.sum_z_[1] = ss[3];
  const auto& rows = b.doubles("series/windows");
  const auto& sizes = b.ints("series/profile_rows");
  std::size_t at = 0;
  for (std::int64_t n : sizes) {
    if (at + kHead + static_cast<std::size_t>(n) * kRow > rows.size())
      throw std::runtime_error("window series: bundle rows truncated");
    const double* d = rows.data() + at;
    WindowSummary w;
    w.lambda_begin = d[0];
    w.lambda_end = d[1];
    w.samples = static_cast<long>(d[2]);
    w.z_top = {d[3], d[4] != 0};
    w.mu = d[5];
    w.mu_err = d[6];
    w.mu_points = static_cast<long>(d[7]);
    w.mean_r[0] = d[8];
    w.mean_r[1] = d[9];
    w.mean_z[0] = d[10];
    w.mean_z[1] = d[11];
    w.band.z_min_valid = d[12];
    w.band.z_max_valid = d[13];
    w.band.top = get_row(d + 16);
    for (std::int64_t r = 0; r < n; ++r) w.band.rows.push_back(get_row(d + kHead + r * kRow));
    s.done_.push_back(std::move(w));
    at += kHead + static_cast<std::size_t>(n) * kRow;
  }
  return s;
}

std::string window_rows_csv(const std::vector<WindowSummary>& ws) {
  csv::Table out;
  out.row({"lambda_begin[rad]", "lambda_end[rad]", "samples", "z_top[m]", "z_top_fallback", "W[m]", "W_err[m]", "R_c[m]",
          "R_c_err[m]", "r2", "band_valid", "mu", "mu_err", "mu_n_points", "mean_r_A[m]", "mean_z_A[m]", "mean_r_B[m]",
          "mean_z_B[m]"});
  for (const WindowSummary& w : ws) {
    const ShearBandRow& t = w.band.top;
    const double v[] = {w.lambda_begin, w.lambda_end, static_cast<double>(w.samples), w.z_top.z,
                        w.z_top.fallback ? 1.0 : 0.0, t.W, t.W_err, t.R_c, t.R_c_err, t.r2, t.valid ? 1.0 : 0.0,
                        w.mu, w.mu_err, static_cast<double>(w.mu_points), w.mean_r[0], w.mean_z[0], w.mean_r[1],
                        w.mean_z[1]};
    for (double x : v) out.num(x);
    out.end_row();
  }
  return out.take();
}

std::string window_profiles_csv(const std::vector<WindowSummary>& ws) {
  csv::Table t;
  t.row({"window", "z[m]", "R_c[m]", "R_c_err[m]", "W[m]", "W_err[m]", "r2", "valid"});
  for (std::size_t j = 0; j < ws.size(); ++j)
    for (const ShearBandRow& r : ws[j].band.rows) {
      t.integer(static_cast<long long>(j));
      for (double x : {r.z, r.R_c, r.R_c_err, r.W, r.W_err, r.r2}) t.num(x);
      t.integer(r.valid ? 1 : 0).end_row();
    }
  return t.take();
}

}  // namespace shz
