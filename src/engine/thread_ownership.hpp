#pragma once
// Which thread owns which particles in a force evaluation (Engine::forces_body),
// and which pairs each thread evaluates for them.
//
// Thread t owns the particles [cut[t], cut[t+1]) (contiguous in the
// Morton-sorted order) and adds every force and torque on them into their
// accumulators itself; no per-pair results are gathered. Its pairs:
//  - its own: those its particles listed (PairList::generator in its range),
//    the contiguous range [pair_cut[t], pair_cut[t+1]) of a list in generator
//    order; it writes their history, overlap and results;
//  - its foreign ones: pairs listed by another thread's particle whose other
//    particle is its own (across the cut, or through a wedge image). It
//    evaluates them again with the same pair kernel (the same bits), and
//    adds only into its own particle's accumulators. It keeps their
//    histories and overlaps in a copy of its own, taken from the list when
//    the ownership is built: since it evaluates them at every force
//    evaluation on the same values as their owner, its copy stays equal to
//    the list's, bit for bit. (Copied from the list at every evaluation
//    instead, the histories were scattered over lines the owner had written
//    a step before: ~10 us per soft 2-thread step, 2026-12-20.)
// Each thread visits its pairs in pair order (foreign ones below its range,
// its own, foreign ones above), so every particle's forces are added in pair
// order, as on one thread: the results do not depend on the thread count.
// The same cut splits the particle loop (walls, kick, drift) that follows.
//
// No thread reads another's particle arrays during a force evaluation: the
// other threads' particles that its pairs (own and foreign) take part in are
// its imports, which it reads from the tail of the particle arrays (indices
// n + import_base + e, Engine::grow_tail) after copying them there from
// their owners' export buffers; its pairs' particle indices are renumbered
// into that tail (own_a, own_b; the foreign pairs' a, b). Why: a thread's
// particles that the others read lie near the cut in space but spread over
// thousands of indices, and each cross-core read made the owner's next
// writes to those cache lines (and to their neighbours' data in the same
// lines) wait for the other core (docs/performance.md, "Particles read across
// cores"). And since each thread then reads only its own particles and its
// copies, it goes on from its pairs to its particles without waiting for the
// others.
//
// Why evaluate the pairs across the cut twice instead of once, with the
// other side's share gathered from stored results: the gather needed a
// per-particle table of pairs (12 B per particle and 8 per pair, rebuilt with
// the list) and made ~1 500 particles per step of the hard anchor change
// cores between the scatter and the integration (docs/performance-history.md, "Two
// threads"); the foreign pairs are ~2 % of the list in a sorted bed
// (~1 000 of 56 000 on the hard anchor).
#include <array>
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"
#include "engine/pair_list.hpp"

namespace shz {

struct ThreadOwnership {
  int threads = 0;               // team size built for; 0: to be built
  bool ordered = true;           // the list is in generator order (else thread 0 evaluates every pair)
  std::vector<long> cut;         // particles of thread t: [cut[t], cut[t+1])
  std::vector<long> pair_cut;    // own pairs of thread t: [pair_cut[t], pair_cut[t+1])
  // What one thread reads and evaluates besides its own particles' data.
  struct Work {
    // Its imports: the other threads' particles its pairs take part in
    // (ascending), at indices n + import_base + e of the particle arrays'
    // tail; each one's owner and slot in that owner's export buffer.
    std::vector<std::int32_t> imported, import_thread, import_slot;
    long import_base = 0;
    // Its particles that other threads import (ascending), and the buffers
    // their x, v, w are copied into for the importers: two, which force
    // evaluations alternate between, so that the particle loop of one
    // evaluation can write the next one's exports into the buffer that the
    // current one's imports do not read (Engine::forces_body).
    std::vector<std::int32_t> exported;
    std::array<std::vector<Vec3>, 2> ex, ev, ew;
    // Its own pairs' a and b with imported particles renumbered into the
    // tail (pair pair_cut[t] + k at k), filled by the thread itself
    // (prepare, from Engine::forces_body) once per build: own_filled.
    std::vector<std::int32_t> own_a, own_b;
    bool own_filled = false;
    // Its foreign pairs as a list of their own (ascending pair indices q;
    // a, b renumbered like own_a, own_b; image copied), which the pair
    // kernel runs on as on any list: history and overlap are their own copy
    // (equal to the list's after every force evaluation, see above), force
    // and nxf are scratch.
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
  long imports = 0;  // all threads' imports: the tail the particle arrays need
  // Seconds thread t spent in its pairs and its particles in the last force
  // evaluation (written by the thread itself).
  std::vector<double> busy;

  bool valid(int tn) const { return threads == tn; }
  void invalidate() { threads = 0; }
  // Serial. Cut: kept if it was made for tn threads and n particles, else
  // from a cost model (each particle 1.2 units plus one per pair it
  // listed). Then the pair cuts, the foreign lists, imports and exports.
  void build(const PairList& pl, long n, int tn);
  // Thread tid, at the start of a force evaluation: own_a, own_b, once per
  // build (the thread fills them itself, so they sit in its own caches).
  void prepare(const PairList& pl, int tid);
  // Thread tid's particle index i as the kernel reads it: its own as they
  // are, another thread's at its import in the tail.
  std::int32_t local_index(int tid, std::int32_t i) const;
  // The particle that local index j of thread tid stands for.
  std::int32_t particle_of(int tid, std::int32_t j) const {
    return j < n_ ? j : work[tid].imported[j - n_ - work[tid].import_base];
  }
  // Serial, after a force evaluation: records busy, and once enough steps
  // are recorded moves the cuts half-way towards equal busy times (cost
  // taken as uniform per particle within each thread's range) and rebuilds
  // the pair cuts, foreign lists, imports and exports. Whether it moved them.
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
