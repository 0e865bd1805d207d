// io::SignalGuard: SIGINT and SIGTERM counted while it lives, the previous
// handlers back after it, and the optional hard exit on the second signal.
#include <gtest/gtest.h>

#include <csignal>

#include "io/signal_guard.hpp"

namespace shz::io {
namespace {

int g_before = 0;
extern "C" void count_before(int) { ++g_before; }

TEST(SignalGuard, CountsSignalsAndRestoresTheHandlers) {
  struct sigaction mine {}, old {};
  mine.sa_handler = count_before;
  sigemptyset(&mine.sa_mask);
  sigaction(SIGTERM, &mine, &old);
  {
    const SignalGuard g;
    EXPECT_EQ(SignalGuard::count(), 0);
    EXPECT_EQ(SignalGuard::last(), SIGTERM);
    std::raise(SIGINT);
    EXPECT_EQ(SignalGuard::count(), 1);
    EXPECT_EQ(SignalGuard::last(), SIGINT);
    std::raise(SIGTERM);
    std::raise(SIGINT);  // no hard exit asked: still counting
    EXPECT_EQ(SignalGuard::count(), 3);
    EXPECT_EQ(g_before, 0);
  }
  std::raise(SIGTERM);  // the handler from before the guard
  EXPECT_EQ(g_before, 1);
  const SignalGuard again;  // a new guard starts from zero
  EXPECT_EQ(SignalGuard::count(), 0);
  sigaction(SIGTERM, &old, nullptr);
}

TEST(SignalGuard, SecondSignalExitsWithTheHardExitCode) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        const SignalGuard g(130);
        std::raise(SIGTERM);
        if (SignalGuard::count() != 1) std::_Exit(1);
        std::raise(SIGINT);
        std::_Exit(0);
      },
      testing::ExitedWithCode(130), "");
}

}  // namespace
}  // namespace shz::io
