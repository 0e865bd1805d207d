#pragma once
// Progress of a long phase (settle, shear) for the person watching: a live
// one-line display on a terminal, periodic plain lines in batch jobs, where
// stderr ends up in a scheduler's log file.
#include <cstdio>
#include <functional>
#include <string>

namespace shz::io {

// "3.2s" under a minute, "2m13s" under an hour, "1h04m" beyond; "--" for
// negative or non-finite input.
std::string format_duration(double seconds);

// (Outside Progress so it can be a defaulted constructor argument.)
struct ProgressOptions {
  // Name of the progress variable in the line; empty: "lambda" for the
  // phase "shear", "t" otherwise.
  std::string quantity;
  // Seconds on a monotonic clock; empty: io::wall_seconds_now(). Tests
  // substitute a fake clock.
  std::function<double()> clock;
  std::FILE* out = stderr;
};

class Progress {
 public:
  using Options = ProgressOptions;

  // `is_terminal` is normally isatty(fileno(stderr)). `log_sink` (may be
  // empty) receives the milestone lines (every 5 % of progress, and the final
  // line) in both modes, so the run log records progress either way.
  Progress(std::string phase, double total, bool is_terminal,
           std::function<void(const std::string&)> log_sink, Options options = {});
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // `done` is the absolute progress (e.g. current lambda). The first call
  // sets the point rates are measured from, so a phase resumed at 40 %
  // estimates its ETA from its own speed, not from 40 % in no time.
  void update(double done, const std::string& extra = "");

  // Final line with the elapsed time of this (possibly resumed) phase.
  void finish(const std::string& extra = "");

  // The status line update() would show now, without the terminal control
  // characters.
  std::string line(double done, const std::string& extra) const;

 private:
  double now() const;
  double fraction(double done) const;
  void emit_plain(const std::string& s);

  std::string phase_, quantity_;
  double total_;
  bool terminal_;
  std::function<void(const std::string&)> sink_;
  std::function<double()> clock_;
  std::FILE* out_;

  double t_start_ = 0;         // clock at construction (for the elapsed time)
  bool have_base_ = false;     // rate baseline set by the first update
  double base_done_ = 0, base_t_ = 0;
  double last_done_ = 0;
  double last_draw_ = -1e300;  // clock of the last terminal redraw
  long last_bucket_ = -1;      // last 5 % milestone reported
  bool drawn_ = false;         // a terminal line is showing and needs a newline
  bool finished_ = false;
};

}  // namespace shz::io
