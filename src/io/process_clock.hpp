#pragma once
// Clocks and process figures: the steady clock of the driver, the study,
// the progress line and the benchmarks; CPU seconds, load, peak memory.
#include <chrono>
#include <ctime>
#include <fstream>
#include <string>

namespace shz::io {

// Seconds on the monotonic clock (std::chrono::steady_clock), the one every
// duration and interval of a run, a study or a benchmark is measured with.
inline double wall_seconds_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// CPU seconds of the whole process (all threads): on a loaded machine the
// one-thread figure per CPU second is far steadier than per wall second.
inline double process_cpu_seconds_now() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// One-minute load average; -1 if unknown.
inline double load_average() {
  std::ifstream f("/proc/loadavg");
  double l = -1;
  f >> l;
  return l;
}

// A line "KEY: n kB" of /proc/self/status in bytes; 0 if unknown.
inline double proc_status_bytes(const char* key) {
  std::ifstream f("/proc/self/status");
  std::string line;
  const std::string k = std::string(key) + ":";
  while (std::getline(f, line))
    if (line.rfind(k, 0) == 0) return 1024.0 * std::stod(line.substr(k.size()));
  return 0;
}

// Peak resident memory of the process (VmHWM) in bytes; 0 if unknown.
inline double peak_rss_bytes() { return proc_status_bytes("VmHWM"); }
// Resident memory now (VmRSS) in bytes; 0 if unknown.
inline double rss_bytes() { return proc_status_bytes("VmRSS"); }

}  // namespace shz::io
