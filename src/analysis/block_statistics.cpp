#include "analysis/block_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace shz {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<double> finite(const std::vector<double>& v) {
  std::vector<double> out;
  for (double x : v)
    if (std::isfinite(x)) out.push_back(x);
  return out;
}
}  // namespace

MeanError mean_error(const std::vector<double>& v) {
  const std::vector<double> f = finite(v);
  MeanError m{kNaN, kNaN, kNaN, static_cast<int>(f.size())};
  if (f.empty()) return m;
  double s = 0;
  for (double x : f) s += x;
  m.mean = s / static_cast<double>(f.size());
  if (f.size() < 2) return m;
  double q = 0;
  for (double x : f) q += (x - m.mean) * (x - m.mean);
  m.sd = std::sqrt(q / static_cast<double>(f.size() - 1));
  m.err = m.sd / std::sqrt(static_cast<double>(f.size()));
  return m;
}

double lag1_autocorrelation(const std::vector<double>& v) {
  const std::vector<double> f = finite(v);
  if (f.size() < 3) return kNaN;
  const double mean = mean_error(f).mean;
  double c0 = 0, c1 = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    c0 += (f[i] - mean) * (f[i] - mean);
    if (i + 1 < f.size()) c1 += (f[i] - mean) * (f[i + 1] - mean);
  }
  return c0 > 0 ? c1 / c0 : kNaN;
}

EnsembleMean ensemble_mean(const std::vector<RunValue>& runs) {
  std::vector<double> values;
  double err2 = 0;
  bool errs_finite = true;
  for (const RunValue& r : runs) {
    if (!std::isfinite(r.value)) continue;
    values.push_back(r.value);
    if (std::isfinite(r.err)) err2 += r.err * r.err;
    else errs_finite = false;
  }
  EnsembleMean e{kNaN, kNaN, kNaN, kNaN, static_cast<int>(values.size())};
  if (values.empty()) return e;
  const MeanError m = mean_error(values);
  const double n = static_cast<double>(values.size());
  e.mean = m.mean;
  e.err_blocks = errs_finite ? std::sqrt(err2) / n : kNaN;
  e.err_between = m.err;
  if (std::isfinite(e.err_blocks) && std::isfinite(e.err_between)) e.err = std::max(e.err_blocks, e.err_between);
  else e.err = std::isfinite(e.err_blocks) ? e.err_blocks : e.err_between;
  return e;
}

}  // namespace shz
