#include "io/signal_guard.hpp"

#include <unistd.h>

#include <atomic>

namespace shz::io {

namespace {

std::atomic<int> g_count{0};
std::atomic<int> g_last{SIGTERM};
std::atomic<int> g_hard_exit{-1};

extern "C" void on_signal(int sig) {
  g_last = sig;
  if (g_count.fetch_add(1) >= 1 && g_hard_exit.load() >= 0) _exit(g_hard_exit.load());
}

}  // namespace

SignalGuard::SignalGuard(int hard_exit_code) {
  g_count = 0;
  g_last = SIGTERM;
  g_hard_exit = hard_exit_code;
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int_);
  sigaction(SIGTERM, &sa, &old_term_);
}

SignalGuard::~SignalGuard() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

int SignalGuard::count() { return g_count.load(); }
int SignalGuard::last() { return g_last.load(); }

}  // namespace shz::io
