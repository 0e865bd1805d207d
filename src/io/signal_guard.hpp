#pragma once
// SIGINT and SIGTERM turned into a count that a long loop polls, for as long
// as the guard lives; the previous handlers come back after it. A run
// checkpoints at its next poll, a study forwards them to its cases. One
// guard at a time.
#include <csignal>

namespace shz::io {

class SignalGuard {
 public:
  // hard_exit_code >= 0: a second signal ends the process at once with that
  // code, for whoever will not wait for the checkpoint.
  explicit SignalGuard(int hard_exit_code = -1);
  ~SignalGuard();
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

  // Signals received since the guard was made, and the last one's number
  // (SIGTERM before any).
  static int count();
  static int last();

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

}  // namespace shz::io
