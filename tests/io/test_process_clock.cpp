// io::wall_seconds_now, the one steady clock of runs, studies, progress and
// benchmarks: it never goes back and measures a sleep.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "io/process_clock.hpp"

namespace shz::io {
namespace {

TEST(ProcessClock, SteadySecondsMeasureASleep) {
  const double t0 = wall_seconds_now();
  double last = t0;
  for (int k = 0; k < 1000; ++k) {
    const double t = wall_seconds_now();
    EXPECT_GE(t, last);
    last = t;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const double dt = wall_seconds_now() - t0;
  EXPECT_GE(dt, 0.019);
  EXPECT_LT(dt, 10.0);
  EXPECT_GE(process_cpu_seconds_now(), 0.0);
}

}  // namespace
}  // namespace shz::io
