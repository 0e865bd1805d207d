#include "io/progress.hpp"

#include <algorithm>
#include <cmath>

#include "io/process_clock.hpp"

namespace shz::io {

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "--";
  char b[48];
  // Round first, then choose the unit, so 59.96 s reads "1m00s", not "60.0s".
  if (std::round(s * 10) / 10 < 60) {
    std::snprintf(b, sizeof b, "%.1fs", std::round(s * 10) / 10);
    return b;
  }
  const double secs = std::round(s);
  if (secs < 3600) {
    const long v = static_cast<long>(secs);
    std::snprintf(b, sizeof b, "%ldm%02lds", v / 60, v % 60);
    return b;
  }
  const double mins = std::round(s / 60);
  if (mins > 1e12) return "--";
  const long long m = static_cast<long long>(mins);
  std::snprintf(b, sizeof b, "%lldh%02lldm", m / 60, m % 60);
  return b;
}

Progress::Progress(std::string phase, double total, bool is_terminal,
                   std::function<void(const std::string&)> log_sink, Options options)
    : phase_(std::move(phase)),
      quantity_(options.quantity.empty() ? (phase_ == "shear" ? "lambda" : "t") : options.quantity),
      total_(total),
      terminal_(is_terminal),
      sink_(std::move(log_sink)),
      clock_(std::move(options.clock)),
      out_(options.out) {
  t_start_ = now();
}

Progress::~Progress() {
  // A phase left by an exception: end the live line so the error message
  // does not get printed onto it.
  if (drawn_ && !finished_ && out_) {
    std::fputc('\n', out_);
    std::fflush(out_);
  }
}

double Progress::now() const {
  return clock_ ? clock_() : wall_seconds_now();
}

double Progress::fraction(double done) const {
  if (!(total_ > 0)) return 1.0;
  const double f = done / total_;
  return std::isfinite(f) ? std::clamp(f, 0.0, 1.0) : 0.0;
}

std::string Progress::line(double done, const std::string& extra) const {
  std::string eta = "--";
  if (have_base_) {
    const double dt = now() - base_t_, dd = done - base_done_;
    if (dt > 0 && dd > 0) eta = format_duration(std::max(0.0, total_ - done) * dt / dd);
  }
  char b[160];
  std::snprintf(b, sizeof b, "[%s] %s %.2f/%.2f  %.1f%%  ETA %s", phase_.c_str(), quantity_.c_str(),
                done, total_, 100.0 * fraction(done), eta.c_str());
  std::string s = b;
  if (!extra.empty()) s += "  " + extra;
  return s;
}

void Progress::emit_plain(const std::string& s) {
  if (out_) {
    std::fprintf(out_, "%s\n", s.c_str());
    std::fflush(out_);
  }
}

void Progress::update(double done, const std::string& extra) {
  if (finished_) return;
  const double t = now();
  if (!have_base_) {
    have_base_ = true;
    base_done_ = done;
    base_t_ = t;
  }
  last_done_ = done;
  const std::string s = line(done, extra);

  // Milestones: the first update (where this phase started or resumed) and
  // every 5 % boundary crossed since.
  const long bucket = static_cast<long>(std::floor(fraction(done) * 20.0 + 1e-9));
  const bool milestone = bucket > last_bucket_;
  if (milestone) last_bucket_ = bucket;

  if (terminal_) {
    if (t - last_draw_ >= 0.25 && out_) {
      // \r + erase-to-end-of-line: a shorter line must not leave the tail of
      // a longer one behind.
      std::fprintf(out_, "\r%s\x1b[K", s.c_str());
      std::fflush(out_);
      last_draw_ = t;
      drawn_ = true;
    }
    if (milestone && sink_) sink_(s);
  } else if (milestone) {
    emit_plain(s);
    if (sink_) sink_(s);
  }
}

void Progress::finish(const std::string& extra) {
  if (finished_) return;
  finished_ = true;
  char b[160];
  std::snprintf(b, sizeof b, "[%s] done %s %.2f/%.2f in %s", phase_.c_str(), quantity_.c_str(),
                have_base_ ? last_done_ : total_, total_, format_duration(now() - t_start_).c_str());
  std::string s = b;
  if (!extra.empty()) s += "  " + extra;
  if (terminal_ && out_) {
    std::fprintf(out_, "\r%s\x1b[K\n", s.c_str());
    std::fflush(out_);
    drawn_ = false;
  } else {
    emit_plain(s);
  }
  if (sink_) sink_(s);
}

}  // namespace shz::io
