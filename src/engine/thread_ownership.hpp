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
//    evaluates them again with the same pair kernel (the same bits), on a
//    copy of them with their history from before this step (their owner
//    overwrites the list's meanwhile; the copy is refreshed after every pair
//    loop), and adds only into its own particle's accumulators.
// Each thread visits its pairs in pair order (foreign ones below its range,
// its own, foreign ones above), so every particle's forces are added in pair
// order, as on one thread: the results do not depend on the thread count.
// The particle loop after the pair loop's barrier has its own split
// (particle_cut), since each of the two loops must be even on its own.
//
// Why evaluate the pairs across the cut twice instead of once, with the
// other side's share gathered from stored results: the gather needed a
// per-particle table of pairs (12 B per particle and 8 per pair, rebuilt with
// the list) and made ~1 500 particles per step of the hard anchor change
// cores between the scatter and the integration (docs/performance-history.md, "Two
// threads"); the foreign pairs are ~2 % of the list in a freshly sorted bed
// (~1 000 of 56 000 on the hard anchor), up to ~8 % long after a re-sort.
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
  // Per thread: its foreign pairs as a list of their own (ascending pair
  // indices q; a, b, image copied), which the pair kernel runs on as on any
  // list: history holds their histories before this step (its updates are
  // thrown away), overlap, force and nxf are scratch.
  struct Foreign {
    std::vector<std::int32_t> q, a, b;
    std::vector<std::int8_t> image;
    std::vector<Vec3> history, force, nxf;
    std::vector<double> overlap;
    long below = 0;  // how many of q are < pair_cut[t]
    // The pairs' particles as a compact view, refilled before every pair
    // loop (Engine::fill_foreign_view): particle[e] is view entry e's
    // particle (ascending), va / vb the pairs' entries. The kernel reads the
    // particles' data from the view and scatters by a and b, so that no
    // thread reads another's particle arrays (see Engine::export_particles).
    std::vector<std::int32_t> particle, va, vb;
    std::vector<Vec3> vx, vv, vw;
    std::vector<double> vradius;
    std::vector<std::int32_t> vspecies;
    // Per view entry: the thread that owns its particle, and (for another
    // thread's) the slot of that thread's export buffer holding it.
    std::vector<std::int32_t> src_thread, src_slot;
    // This thread's particles that other threads' views hold, and the
    // buffer it copies their x, v, w into before each pair loop.
    std::vector<std::int32_t> exported;
    std::vector<Vec3> ex, ev, ew;
    std::size_t size() const { return q.size(); }
  };
  std::vector<Foreign> foreign;
  // The particle loop's split (walls, kick, drift), balanced on its own:
  // the loops are separated by a barrier, so each must be even.
  std::vector<long> particle_cut;
  // Seconds thread t spent in its pairs and in its particles in the last
  // force evaluation (written by the thread itself).
  std::vector<double> busy_pairs, busy_particles;

  bool valid(int tn) const { return threads == tn; }
  void invalidate() { threads = 0; }
  // Serial. Particle cut: kept if it was made for tn threads and n
  // particles, else from a cost model (each particle 1.2 units plus one per
  // pair it listed). Then the pair cuts, the foreign lists and their
  // histories.
  void build(const PairList& pl, long n, int tn);
  // Thread tid copies the histories of its foreign pairs (after a pair loop,
  // before the next one: nobody writes them meanwhile).
  void snapshot(const PairList& pl, int tid);
  // Serial, after a force evaluation: records busy, and once enough steps
  // are recorded moves the cuts half-way towards equal busy times (cost
  // taken as uniform per particle within each thread's range) and rebuilds
  // the pair cuts and foreign lists. Whether it moved them.
  bool rebalance(const PairList& pl, long n);
  std::size_t bytes() const;
  long owner(long i) const {  // thread owning particle i
    int t = 0;
    while (t + 1 < threads && i >= cut[t + 1]) ++t;
    return t;
  }

 private:
  void assign_pairs(const PairList& pl);
  long n_ = -1;                  // particles the cut was made for
  std::vector<double> samples_;  // busy of the recorded steps, thread-major per step
};

}  // namespace shz
