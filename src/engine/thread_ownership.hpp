#pragma once
// Which thread owns which particles in a force evaluation (Engine), which
// pairs each thread evaluates for them, and the halo between the threads.
//
// Thread t owns the particles [cut[t], cut[t+1]) (contiguous in their sorted
// order, engine/locality_order.hpp) and adds every force and torque on them
// into their accumulators itself. Its pairs:
//  - its own: those its particles listed (PairList::generator in its range),
//    the contiguous range [pair_cut[t], pair_cut[t+1]) of a list in
//    generator order; it writes their history, overlap and results;
//  - its foreign ones: pairs listed by another thread's particle whose other
//    particle it owns (across the cut, or through a wedge image). It
//    evaluates them again with the same kernel (the same bits) and adds only
//    into its own particle, on its own copy of their histories and overlaps,
//    which stays equal to the list's because both evaluations compute the
//    same values.
// Each thread visits its pairs in pair order (foreign ones below its range,
// its own, foreign ones above), so every particle's forces are added in pair
// order, as on one thread: the results do not depend on the thread count.
// The other threads' particles that its pairs read are its imports
// (engine/halo.hpp), at indices in the particle arrays' tail into which its
// pairs' a and b are renumbered. Why this design, and what it replaced:
// docs/performance.md, "Two threads".
#include <array>
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"
#include "engine/halo.hpp"
#include "engine/pair_list.hpp"

namespace shz {

struct ThreadOwnership {
  int threads = 0;               // team size built for; 0: to be built
  bool ordered = true;           // the list is in generator order (else thread 0 evaluates every pair)
  std::vector<long> cut;         // particles of thread t: [cut[t], cut[t+1])
  std::vector<long> pair_cut;    // own pairs of thread t: [pair_cut[t], pair_cut[t+1])
  // What one thread evaluates besides its own pairs, and how it addresses
  // them.
  struct Work {
    // Its own pairs' a and b with imported particles renumbered into the
    // tail (pair pair_cut[t] + k at k), filled by the thread itself
    // (prepare) once per build: own_filled.
    std::vector<std::int32_t> own_a, own_b;
    bool own_filled = false;
    // Its foreign pairs as a list of their own (ascending pair indices q;
    // a, b renumbered like own_a, own_b; image copied), which the pair
    // kernel runs on as on any list: history and overlap are their own copy,
    // force and nxf are scratch.
    std::vector<std::int32_t> q, a, b;
    std::vector<std::int8_t> image;
    std::vector<Vec3> history, force, nxf;
    std::vector<double> overlap;
    long below = 0;  // how many of q are < pair_cut[t]
    std::size_t size() const { return q.size(); }
    // Empty, keeping the arrays' storage: a build after every rebuild of the
    // list would otherwise allocate (and fault in) them afresh.
    void clear();
  };
  std::vector<Work> work;
  Halo halo;  // the threads' imports and exports
  // Seconds thread t spent in its pairs and its particles in the last force
  // evaluation (written by the thread itself).
  std::vector<double> busy;

  bool valid(int tn) const { return threads == tn; }
  void invalidate() {
    threads = 0;
    halo.forget();
  }
  // Serial. Cut: kept if it was made for tn threads and n particles, else
  // from a cost model (each particle 1.2 units plus one per pair it
  // listed). Then the pair cuts, the foreign lists and the halo.
  void build(const PairList& pl, long n, int tn);
  // Thread tid, at the start of a force evaluation: own_a, own_b, once per
  // build (the thread fills them itself, so they sit in its own caches).
  void prepare(const PairList& pl, int tid);
  // Thread tid's particle index i as the kernel reads it: its own as they
  // are, another thread's at its import in the tail.
  std::int32_t local_index(int tid, std::int32_t i) const {
    return i >= cut[tid] && i < cut[tid + 1] ? i : halo.tail_index(tid, i);
  }
  // The particle that local index j of thread tid stands for.
  std::int32_t particle_of(int tid, std::int32_t j) const { return halo.particle_at(tid, j); }
  // Serial, after a force evaluation: records busy, and once enough steps
  // are recorded moves the cuts half-way towards equal busy times (cost
  // taken as uniform per particle within each thread's range) and rebuilds
  // the pair cuts, foreign lists and the halo. Whether it moved them.
  bool rebalance(const PairList& pl, long n);
  std::size_t bytes() const;
  long owner(long i) const {  // thread owning particle i
    int t = 0;
    while (t + 1 < threads && i >= cut[t + 1]) ++t;
    return t;
  }

 private:
  void assign_pairs(const PairList& pl);
  void reset_work(int tn);  // work for tn threads, every one cleared
  long n_ = -1;                  // particles the cut was made for
  std::vector<double> samples_;  // busy of the recorded steps, thread-major per step
};

}  // namespace shz
