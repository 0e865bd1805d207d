#pragma once
// Process settings that libgomp and glibc read when the program loads, before
// main: set once and the program re-executed (shearzone and the bench binary).
//
// - Waiting at barriers. libgomp's default busy-waits 300 000 spins before
//   sleeping, which collapses when another process shares the cores (seen:
//   96 % of the time spinning, 20x slower steps on a loaded 2-core machine).
//   Pure passive waiting (a futex sleep at every barrier) cost ~40 us at the
//   pair loop's barrier on a VM, with 3-4 barriers per step. A short spin,
//   GOMP_SPINCOUNT=3000, keeps most barriers awake: +3 to +22 % on
//   2 threads idle (4 of 4 interleaved pairs, hard anchor), and on a loaded
//   machine it is as fast as passive waiting while 30000 spins halve the speed
//   (docs/performance-history.md, "Threads").
// - Transparent huge pages for the heap (glibc.malloc.hugetlb=1) where the
//   system leaves them to madvise (Debian's default is "always"): fewer TLB
//   misses on the particle and pair arrays, -15 to -25 % neighbour-search time.
// An explicit user setting of any of these variables is respected.
//
// Thread binding (OMP_PROC_BIND, OMP_PLACES) is the user's to ask for, with
// one catch handled here: libgomp binds the initial thread to the first place
// as the library loads, before main, and a process exec'd or forked from that
// thread inherits the one place as its whole CPU mask. Re-executed so, every
// thread of the run shared one CPU (seen: OMP_PROC_BIND=true, 2 threads, both
// on CPU 0, 2 threads slower than 1).
#include <omp.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

namespace shz::io {

// The CPUs of every OpenMP place: the process's mask as libgomp found it at
// start (or the user's OMP_PLACES within it). False without places (no
// binding asked for), and then nothing was bound.
inline bool cpus_of_all_places(cpu_set_t& set) {
  CPU_ZERO(&set);
  const int places = omp_get_num_places();
  for (int p = 0; p < places; ++p) {
    std::vector<int> ids(static_cast<std::size_t>(std::max(0, omp_get_place_num_procs(p))));
    omp_get_place_proc_ids(p, ids.data());
    for (const int id : ids)
      if (id >= 0 && id < CPU_SETSIZE) CPU_SET(id, &set);
  }
  return CPU_COUNT(&set) > 0;
}
// Undoes libgomp's binding of the calling (initial) thread before an exec.
inline void unbind_from_first_place() {
  cpu_set_t set;
  if (cpus_of_all_places(set)) sched_setaffinity(0, sizeof set, &set);  // on failure: keep the narrower mask
}

inline void reexec_with_runtime_defaults(char** argv) {
  if (std::getenv("SHEARZONE_NO_REEXEC") != nullptr) return;
  bool changed = false;
  if (std::getenv("OMP_WAIT_POLICY") == nullptr && std::getenv("GOMP_SPINCOUNT") == nullptr) {
    setenv("GOMP_SPINCOUNT", "3000", 1);
    changed = true;
  }
  if (std::getenv("GLIBC_TUNABLES") == nullptr) {
    setenv("GLIBC_TUNABLES", "glibc.malloc.hugetlb=1", 1);
    changed = true;
  }
  if (!changed) return;
  setenv("SHEARZONE_NO_REEXEC", "1", 1);
  unbind_from_first_place();
  execv("/proc/self/exe", argv);  // on failure just continue with the defaults
}

// "OMP_WAIT_POLICY=..., GOMP_SPINCOUNT=..." as this process runs (for reports).
inline std::string omp_wait_summary() {
  const char* wp = std::getenv("OMP_WAIT_POLICY");
  const char* sc = std::getenv("GOMP_SPINCOUNT");
  return std::string("OMP_WAIT_POLICY=") + (wp ? wp : "default") + ", GOMP_SPINCOUNT=" + (sc ? sc : "default");
}

}  // namespace shz::io
