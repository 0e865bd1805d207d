// Progress reporting: durations, plain lines every five percent with an ETA,
// terminal redraws.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "io/progress.hpp"
#include "io_fixtures.hpp"

using namespace shz;
using namespace shz::io;
using namespace shz::iotest;

TEST(ProgressFormat, FormatDurationExamples) {
  EXPECT_EQ(format_duration(3.2), "3.2s");
  EXPECT_EQ(format_duration(0), "0.0s");
  EXPECT_EQ(format_duration(59.94), "59.9s");
  EXPECT_EQ(format_duration(59.96), "1m00s");
  EXPECT_EQ(format_duration(133), "2m13s");
  EXPECT_EQ(format_duration(3599.4), "59m59s");
  EXPECT_EQ(format_duration(3599.6), "1h00m");
  EXPECT_EQ(format_duration(3840), "1h04m");
  EXPECT_EQ(format_duration(100 * 3600 + 59 * 60), "100h59m");
  EXPECT_EQ(format_duration(-1), "--");
  EXPECT_EQ(format_duration(std::nan("")), "--");
  EXPECT_EQ(format_duration(std::numeric_limits<double>::infinity()), "--");
}

namespace {
struct FakeClock {
  double t = 1000;
  std::function<double()> fn() { return [this] { return t; }; }
};
}  // namespace

TEST(ProgressReport, PlainLinesEveryFivePercentWithEta) {
  FakeClock clk;
  std::vector<std::string> sink;
  std::FILE* out = std::tmpfile();
  {
    Progress p("shear", 3.0, false, [&](const std::string& s) { sink.push_back(s); },
               {"", clk.fn(), out});
    for (int i = 0; i <= 300; ++i) {
      p.update(0.01 * i, "mu 0.31");
      clk.t += 1.0;
    }
    p.finish();
  }
  ASSERT_EQ(sink.size(), 22u);  // 0 %, 5 %, ..., 100 %, and the final line
  // At lambda 1.20 of 3.00 after 120 s: 180 s left.
  EXPECT_EQ(sink[8], "[shear] lambda 1.20/3.00  40.0%  ETA 3m00s  mu 0.31");
  EXPECT_EQ(sink[0], "[shear] lambda 0.00/3.00  0.0%  ETA --  mu 0.31");
  EXPECT_EQ(sink.back(), "[shear] done lambda 3.00/3.00 in 5m01s");
  std::rewind(out);
  std::string printed;
  char buf[256];
  while (std::fgets(buf, sizeof buf, out)) printed += buf;
  std::fclose(out);
  EXPECT_EQ(std::count(printed.begin(), printed.end(), '\n'), 22);
  EXPECT_EQ(printed.find('\r'), std::string::npos);
}

TEST(ProgressReport, ResumedPhaseMeasuresRateFromResumePoint) {
  FakeClock clk;
  std::vector<std::string> sink;
  Progress p("shear", 3.0, false, [&](const std::string& s) { sink.push_back(s); },
             {"", clk.fn(), nullptr});
  clk.t += 50;       // setup time before the first update is not progress
  p.update(1.5);     // resumed at 50 %
  clk.t += 10;
  p.update(1.6);     // 0.1 per 10 s: 1.4 left = 140 s
  EXPECT_EQ(p.line(1.6, ""), "[shear] lambda 1.60/3.00  53.3%  ETA 2m20s");
  ASSERT_EQ(sink.size(), 1u);
  EXPECT_EQ(sink[0], "[shear] lambda 1.50/3.00  50.0%  ETA --");
}

TEST(ProgressReport, TerminalRedrawsAtMostFourTimesPerSecond) {
  FakeClock clk;
  std::vector<std::string> sink;
  std::FILE* out = std::tmpfile();
  {
    Progress p("settle", 1.0, true, [&](const std::string& s) { sink.push_back(s); },
               {"", clk.fn(), out});
    for (int i = 0; i < 100; ++i) {  // 100 updates over 6.25 s (steps exact in binary)
      p.update(0.01 * i);
      clk.t += 0.0625;
    }
    p.finish();
  }
  std::rewind(out);
  std::string printed;
  int c;
  while ((c = std::fgetc(out)) != EOF) printed += static_cast<char>(c);
  std::fclose(out);
  const auto redraws = std::count(printed.begin(), printed.end(), '\r');
  EXPECT_EQ(redraws, 25 + 1);  // every 4th update (0.25 s apart), plus the final line
  EXPECT_EQ(std::count(printed.begin(), printed.end(), '\n'), 1);
  EXPECT_NE(printed.find("[settle] t 0.00/1.00"), std::string::npos);
  EXPECT_NE(printed.find("[settle] done t 0.99/1.00 in 6.3s\x1b[K\n"), std::string::npos);
  EXPECT_EQ(sink.size(), 21u);  // the log still gets the 5 % milestones and the end
}
