#include "engine/engine.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "contact/contact_law.hpp"
#include "core/hash.hpp"
#include "engine/candidate_filter.hpp"
#include "engine/cell_grid.hpp"
#include "engine/locality_order.hpp"

namespace shz {

namespace {
constexpr std::uint8_t kFree = static_cast<std::uint8_t>(Motion::Free);
constexpr std::uint8_t kGluedRot = static_cast<std::uint8_t>(Motion::GluedRotating);

std::uint64_t pair_key(std::int64_t ia, std::int64_t ib) {
  return (static_cast<std::uint64_t>(ia) << 32) | static_cast<std::uint64_t>(ib);
}

struct RebuildScratch {
  std::vector<std::int8_t> wrap, img;                // per particle; per image
  // Histories of the touching pairs (a, b: indices after this rebuild's
  // re-sort). By generator (by_generator): in the old list's order, and
  // old_start[g] .. old_start[g + 1] are those the search of particle g (its
  // index before the re-sort) had listed. Otherwise bucketed by a: old_b /
  // old_h[old_start[a] .. old_start[a + 1]) are the pairs of a.
  std::vector<std::int32_t> old_a, old_b, old_start;
  std::vector<std::uint64_t> old_key;                // pair_key(old_a, old_b), by generator
  bool by_generator = false;
  std::vector<Vec3> old_h;
  std::vector<std::int32_t> new_index;                // per particle: its index after the re-sort
  std::vector<std::int32_t> start, order, items, src, cell, fill;
  std::vector<Vec3> img_x;                           // periodic images near the wedge faces
  // The grid's items in bin order (cell by cell), with what the candidate
  // test reads of them: the cells of one stencil row are then one
  // contiguous run of each array instead of scattered reads of 4 arrays.
  BinnedItems binned;
  std::vector<std::vector<std::int32_t>> buf_a, buf_b;  // candidate pairs per thread
  std::vector<std::vector<std::int8_t>> buf_k;
};

inline WallTouch touch_wall(const WallSet& ws, int wi, const Vec3& x, double R) {
  const int nf = static_cast<int>(ws.floors.size());
  return wi < nf ? ws.floors[wi].touch(x, R) : ws.cylinders[wi - nf].touch(x, R);
}

// Whether the wall point belongs to the rotating disk assembly (for the torque).
inline bool wall_rotates(const WallSet& ws, int wi, const Vec3& point) {
  const int nf = static_cast<int>(ws.floors.size());
  if (wi < nf) {
    const FloorPlane& fl = ws.floors[wi];
    const double r2 = point.x * point.x + point.y * point.y;
    return (r2 < fl.split_radius * fl.split_radius ? fl.omega_inner : fl.omega_outer) != 0.0;
  }
  return ws.cylinders[wi - nf].omega != 0.0;
}

// The pair kernel's list arrays pointed at `list`: the engine's PairList or a
// thread's foreign pairs, ThreadOwnership::Work (the same arrays).
template <class List>
void point_at_list(PairKernelArgs& g, List& list) {
  g.a = list.a.data();
  g.b = list.b.data();
  g.image = list.image.data();
  g.force = list.force.data();
  g.nxf = list.nxf.data();
  g.history = list.history.data();
  g.overlap = list.overlap.data();
}

}  // namespace

// The imports' tail of x, v, w, radius and species (engine/thread_ownership.hpp,
// at indices n and up): grown to n + own_.imports before a force evaluation
// and kept across the steps of one run() (drift_next), trimmed before a
// rebuild (which re-sorts the arrays) and at the end of the run, so that
// outside the engine's steps every array holds exactly the n particles.
// Why kept rather than grown and trimmed at every step: the growth
// zero-fills ~1 400 entries x 84 B on the master thread, and the importing
// thread's first writes then take those lines from the master's cache,
// ~7.6 us of a ~1 ms soft 2-thread step (measured, 2026-12-20). Capacity is
// reserved with some room (a rebalance changes the imports by a few), so
// that a growth neither reallocates nor (as a plain resize past the capacity
// would) doubles it. The threads fill their own entries (forces_body); the
// zeros that resize writes are never read.
void Engine::grow_tail() {
  const std::size_t n = p_.size(), need = n + static_cast<std::size_t>(own_.imports);
  if (p_.x.size() == need) return;
  const std::size_t room = need + need / 256 + 64;
  auto fit = [&](auto& v) {
    if (v.capacity() < need) v.reserve(room);
    v.resize(need);
  };
  fit(p_.x);
  fit(p_.v);
  fit(p_.w);
  fit(p_.radius);
  fit(p_.species);
  tail_static_ = false;
}

void Engine::trim_tail() {
  const std::size_t n = p_.size();
  if (p_.x.size() == n) return;
  p_.x.resize(n);
  p_.v.resize(n);
  p_.w.resize(n);
  p_.radius.resize(n);
  p_.species.resize(n);
  tail_static_ = false;
}

Engine::Engine(Particles particles, WallSet walls, Wedge wedge, PairTable table, EngineConfig cfg)
    : p_(std::move(particles)), walls_(std::move(walls)), wedge_(wedge), table_(std::move(table)), cfg_(cfg) {
  if (walls_.count() > kMaxWalls) throw std::invalid_argument("engine: too many walls");
  rot_plus_ = wedge_.rotation(+1);
  rot_minus_ = wedge_.rotation(-1);
  kernel_ = resolve_pair_kernel(cfg_.kernel);
  pair_fn_ = pair_kernel_function(kernel_);
  wall_fn_ = wall_kernel_function(kernel_);
  filter_fn_ = candidate_filter_function(kernel_);
}

void Engine::ensure_thread_scratch() {
  const std::size_t nth = static_cast<std::size_t>(omp_get_max_threads());
  if (wall_contacts_.size() < nth) wall_contacts_.resize(nth);
  if (drift_max_d2_.size() < nth) drift_max_d2_.resize(nth);
}

void Engine::wall_contacts(long p0, long p1, double wall_dt, std::array<WallContacts, kMaxWalls>& out) const {
  WallKernelArgs a;
  a.walls = &walls_;
  a.x = p_.x.data();
  a.v = p_.v.data();
  a.w = p_.w.data();
  a.radius = p_.radius.data();
  a.motion = p_.motion.data();
  a.species = p_.species.data();
  a.table = table_.size() > 0 ? &table_.wall(0) : nullptr;
  a.n_species = table_.size();
  a.dt = wall_dt;
  a.p0 = p0;
  a.p1 = p1;
  for (int wi = 0; wi < walls_.count(); ++wi) {
    a.wall = wi;
    a.history = p_.wall_history[wi].data();
    a.out = &out[wi];
    wall_fn_(a);
  }
}

void Engine::ensure_forces() {
  if (have_forces_) return;
  if (need_rebuild_) rebuild();
  // Forces only: zero-length kick (and wall springs not advanced).
  forces_and_kick(cfg_.dt, 0.0, 0.0, true);
  have_forces_ = true;
}

// Inlined into both loops (out of line it was a call per particle).
[[gnu::always_inline]] inline double Engine::kick_and_drift(long i, double dt, double h, const RotZ& spin) {
  // Locals rather than re-reads of p_: the stores to f and t below may alias
  // x as far as the compiler knows, and re-reading x just after storing it
  // stalled on the store.
  const std::uint8_t m = p_.motion[i];
  Vec3 x = p_.x[i];
  if (m == kFree) {
    const Vec3 v = p_.v[i] + (h * p_.inv_mass[i]) * p_.f[i];
    p_.v[i] = v;
    p_.w[i] += (h * p_.inv_inertia[i]) * p_.t[i];
    x += dt * v;
    p_.x[i] = x;
  } else if (m == kGluedRot) {
    x = spin(x);
    p_.x[i] = x;
    p_.v[i] = rigid_rotation_velocity(glued_omega_, x);
    p_.w[i] = {0, 0, glued_omega_};
  }
  // Used: now the accumulators of the pair loop's scatter (forces_body).
  p_.f[i] = Vec3{};
  p_.t[i] = Vec3{};
  return norm2(x - x_ref_[i]);
}

void Engine::advance(bool store, bool drift_next) {
  ensure_forces();
  const double dt = cfg_.dt;
  const double h = 0.5 * dt;
  const long n = static_cast<long>(p_.size());
  const RotZ spin = RotZ::angle(glued_omega_ * dt);
  const double half_skin2 = 0.25 * cfg_.skin * cfg_.skin;
  double max_d2 = 0;
  ensure_thread_scratch();
  ensure_ownership();
  const double c0 = omp_get_wtime();
  double c1 = c0;
  const bool drifted = drifted_;
  if (drifted) {
    // The last particle loop drifted already: its displacements.
    for (double d2 : drift_max_d2_) max_d2 = std::max(max_d2, d2);
    drifted_ = false;
  }
  // Every thread of the team writes its own (forces_body).
  if (drift_next) std::fill(drift_max_d2_.begin(), drift_max_d2_.end(), 0.0);
  grow_tail();
  if (drifted) {
    if (!(max_d2 > half_skin2 || need_rebuild_)) {
#pragma omp parallel
      forces_body(dt, dt, h, store, drift_next);
    }
  } else {
    // One parallel region per step unless the list must be rebuilt: drift,
    // then (all threads see the reduced displacement after the loop's
    // barrier) either the forces right away or, outside the region, rebuild
    // + forces.
#pragma omp parallel
    {
#pragma omp for schedule(static) reduction(max : max_d2)
      for (long i = 0; i < n; ++i) {
        const double d2 = kick_and_drift(i, dt, h, spin);
        if (d2 > max_d2) max_d2 = d2;
      }
#pragma omp master
      c1 = omp_get_wtime();
      if (!(max_d2 > half_skin2 || need_rebuild_)) forces_body(dt, dt, h, store, drift_next);
    }
  }
  phase_.drift += c1 - c0;
  ++phase_.steps;
  if (max_d2 > half_skin2 || need_rebuild_) {
    const double r0 = omp_get_wtime();
    trim_tail();
    rebuild();
    const double r1 = omp_get_wtime();
    phase_.neighbour += r1 - r0;
    forces_and_kick(dt, dt, h, store, drift_next);
    const double r2 = omp_get_wtime();
    phase_.pairs += pairs_done_clock_ - r1;
    phase_.particles += r2 - pairs_done_clock_;
  } else {
    const double c3 = omp_get_wtime();
    phase_.pairs += pairs_done_clock_ - c1;
    // Steps with a rebuild are left out of the trial: their pair loop
    // follows the rebuild's passes over memory.
    if (cfg_.prefetch_from < 0) prefetch_tuner_.record(pairs_done_clock_ - c1);
    phase_.particles += c3 - pairs_done_clock_;
    after_forces(n, drift_next);
    if (!drift_next) trim_tail();
  }
  drifted_ = drift_next;
  ++steps_;
  time_ = static_cast<double>(steps_) * dt;
}

void Engine::rebuild() {
  const std::size_t n = p_.size();
  exports_ready_ = false;  // the particles move to new indices, some turn with the wedge
  // Temporaries of the rebuild (freed at the end: a rebuild every ~100 steps
  // makes their allocation negligible, and keeping them would add ~40 % to the
  // memory held between rebuilds).
  RebuildScratch s;
  // 1. Wrap into the wedge; everything vectorial turns with the particle.
  s.wrap.assign(n, 0);
  if (wedge_.periodic()) {
    // A particle well inside a sector narrower than pi (both faces farther
    // than 1e-9 (|x| + |y|), at least 1e-9 of its distance from the axis)
    // needs no wrap_count: its atan2 was most of this loop, and it could
    // only give 0 there.
    const double c = std::cos(wedge_.angle), sn = std::sin(wedge_.angle);
    const bool narrow = wedge_.angle < kPi;
    // Every particle on its own: the same bits on any number of threads.
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& xi = p_.x[i];
      const double tol = 1e-9 * (std::abs(xi.x) + std::abs(xi.y));
      if (narrow && xi.y > tol && sn * xi.x - c * xi.y > tol) continue;
      const int k = wedge_.wrap_count(xi);
      if (k == 0) continue;
      const RotZ r = wedge_.rotation(k);
      p_.x[i] = r(p_.x[i]);
      p_.v[i] = r(p_.v[i]);
      p_.w[i] = r(p_.w[i]);
      p_.f[i] = r(p_.f[i]);
      p_.t[i] = r(p_.t[i]);
      for (auto& hw : p_.wall_history) hw[i] = r(hw[i]);
      s.wrap[i] = static_cast<std::int8_t>(k);
    }
  }
  // 2. Keep the histories of touching pairs. A pair's a is the one with the
  // smaller persistent id in the old list and in the new, so a history moves
  // to the new pair with the same (a, b), whatever the images.
  //
  // The list is in the order of the particles whose search found its pairs
  // (PairList::generator: the smaller index, or a for a wedge image), and so is
  // the new one. So the kept histories, in the old list's order, are already
  // grouped by generator, and the new pair (a, b) finds its history in the
  // group of its own generator: the same as the old one's, unless a or b
  // wrapped through a wedge face since (only a wrap changes whether a pair
  // meets through an image; the wedge's safe radius rules out seeing both),
  // and then in the group of the other. That needs no sort of the kept
  // histories (the counting sort by a below cost 1.5-1.8 ms per rebuild at
  // 45 000 particles); a list out of that order (none the engine builds)
  // takes the lookup by a.
  // At most every pair: reserved, so that the arrays do not grow by copies.
  s.old_a.reserve(pairs_.size());
  s.old_b.reserve(pairs_.size());
  s.old_h.reserve(pairs_.size());
  s.old_start.assign(n + 1, 0);
  s.by_generator = true;
  std::int32_t last_gen = 0;
  for (std::size_t q = 0; q < pairs_.size(); ++q) {
    const std::int32_t gen = pairs_.generator(q);
    s.by_generator = s.by_generator && gen >= last_gen;
    last_gen = gen;
    if (pairs_.history[q] == Vec3{}) continue;
    const int a = pairs_.a[q];
    const RotZ r = wedge_.rotation(s.wrap[a]);
    s.old_a.push_back(a);
    s.old_b.push_back(pairs_.b[q]);
    s.old_h.push_back(r(pairs_.history[q]));
    ++s.old_start[gen + 1];
  }
  if (s.by_generator)
    for (std::size_t i = 0; i < n; ++i) s.old_start[i + 1] += s.old_start[i];
  double r_max = 0;
  for (double R : p_.radius) r_max = std::max(r_max, R);
  const double cut_cell = 2 * r_max + cfg_.skin;

  // 3. Re-sort particles by cell now and then, for memory locality.
  s.img_x.clear();
  const bool resorted = rebuilds_ % std::max(1, cfg_.sort_every) == 0;
  if (resorted) {
    locality_order(p_.x, CellGrid::around(p_.x, cut_cell), s.order);
    p_.permute(s.order);
    // The kept histories follow their particles to the new indices.
    s.new_index.resize(n);
    for (std::size_t k = 0; k < n; ++k) s.new_index[s.order[k]] = static_cast<std::int32_t>(k);
    for (auto& a : s.old_a) a = s.new_index[a];
    for (auto& b : s.old_b) b = s.new_index[b];
  }
  // Otherwise: counting sort of the kept histories by a (stable: pair order within a).
  if (!s.by_generator && !s.old_a.empty()) {
    const std::size_t m = s.old_a.size();
    s.old_start.assign(n + 1, 0);
    for (std::int32_t a : s.old_a) ++s.old_start[a + 1];
    for (std::size_t i = 0; i < n; ++i) s.old_start[i + 1] += s.old_start[i];
    s.fill.assign(s.old_start.begin(), s.old_start.end() - 1);
    std::vector<std::int32_t> bs(m);
    std::vector<Vec3> hs(m);
    for (std::size_t e = 0; e < m; ++e) {
      const std::int32_t slot = s.fill[s.old_a[e]]++;
      bs[slot] = s.old_b[e];
      hs[slot] = s.old_h[e];
    }
    s.old_b.swap(bs);
    s.old_h.swap(hs);
  }

  // 4. Periodic images of particles near the wedge faces; item k of the grid
  // is particle k for k < n and image k - n after that.
  s.src.clear();
  s.img.clear();
  if (wedge_.periodic()) {
    const double c = std::cos(wedge_.angle), sn = std::sin(wedge_.angle);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& x = p_.x[i];
      const double d0 = x.y;                 // distance to the face theta = 0
      const double d1 = sn * x.x - c * x.y;  // distance to the face theta = alpha
      const double r2 = x.x * x.x + x.y * x.y;
      if (d0 < cut_cell || r2 < cut_cell * cut_cell) {
        s.img_x.push_back(rot_plus_(x)); s.src.push_back(static_cast<std::int32_t>(i)); s.img.push_back(1);
      }
      if (d1 < cut_cell || r2 < cut_cell * cut_cell) {
        s.img_x.push_back(rot_minus_(x)); s.src.push_back(static_cast<std::int32_t>(i)); s.img.push_back(-1);
      }
    }
  }
  // The cells in slabs across the grid's longest axis, as the particles are
  // (engine/locality_order.hpp): the items binned in that order lie in
  // memory about as the particles do, and each particle's stencil reads
  // runs of them near those of the particles before it. In x-fastest order
  // the stencil's rows of one slab were ~800 short runs spread over the
  // binned arrays, and the search cost 30 % more per particle at 199 679
  // particles than at 2 172 (docs/performance.md, "Slabs").
  CellGrid g = CellGrid::around(p_.x, s.img_x, cut_cell);
  g.axes = g.axes_by_length();
  g.bin(p_.x, s.img_x, s.start, s.items, s.cell, s.fill);

  // 5. Candidate pairs, per particle in index order; per-thread buffers over
  // contiguous chunks concatenate to the same list for any thread count.
  const int nth = omp_get_max_threads();
  s.buf_a.resize(nth);
  s.buf_b.resize(nth);
  s.buf_k.resize(nth);
  const long ln = static_cast<long>(n);
  const long n_items = static_cast<long>(s.items.size());
  s.binned.resize(static_cast<std::size_t>(n_items));
  const std::int32_t* start = s.start.data();
  const std::int32_t* items = s.items.data();
  BinnedItems& binned = s.binned;
  const BinnedView bv(binned);
  const CandidateFilterFn filter = filter_fn_;
  const double skin = cfg_.skin;
#pragma omp parallel num_threads(nth)
  {
#pragma omp for schedule(static)
    for (long t = 0; t < n_items; ++t) {
      const int e = items[t];
      const bool is_img = e >= ln;
      const int j = is_img ? s.src[e - ln] : e;
      const Vec3& x = is_img ? s.img_x[e - ln] : p_.x[j];
      binned.x[t] = x.x;
      binned.y[t] = x.y;
      binned.z[t] = x.z;
      binned.radius[t] = p_.radius[j];
      binned.id[t] = p_.id[j];
      binned.j[t] = j;
      binned.image[t] = is_img ? s.img[e - ln] : std::int8_t{0};
      binned.free[t] = p_.motion[j] == kFree ? 1 : 0;
    }
    const int tid = omp_get_thread_num();
    const int tn = omp_get_num_threads();
    const long lo = ln * tid / tn, hi = ln * (tid + 1) / tn;
    // Filled here and moved to s.buf_* at the end: the threads' vector
    // headers share a cache line there, and every push_back writes its own.
    // Taken from there with the last rebuild's storage: new vectors of this
    // size are fresh pages from the kernel, each faulted in and zeroed (2 %
    // of a step at 200 000 particles, perf, 2026-12-20).
    std::vector<std::int32_t> ba = std::move(s.buf_a[tid]), bb = std::move(s.buf_b[tid]);
    std::vector<std::int8_t> bk = std::move(s.buf_k[tid]);
    ba.clear();
    bb.clear();
    bk.clear();
    // The last list's size is a good guess: candidates change little per rebuild.
    const std::size_t guess = pairs_.size() * 11 / (10 * static_cast<std::size_t>(tn)) + 16;
    ba.reserve(guess);
    bb.reserve(guess);
    bk.reserve(guess);
    std::vector<std::int32_t> sel;
    CandidateQuery cq;
    cq.skin = skin;
    for (long i = lo; i < hi; ++i) {
      const Vec3 xi = p_.x[i];
      cq.x = xi.x;
      cq.y = xi.y;
      cq.z = xi.z;
      cq.radius = p_.radius[i];
      cq.free = p_.motion[i] == kFree;
      cq.id = p_.id[i];
      cq.i = static_cast<std::int32_t>(i);
      int runs[18], total = 0;
      const int n_runs = g.stencil_runs(start, g.cx(xi.x), g.cy(xi.y), g.cz(xi.z), runs, &total);
      if (sel.size() < static_cast<std::size_t>(total + kSelPad)) sel.resize(static_cast<std::size_t>(total + kSelPad));
      const int m = filter(bv, cq, runs, n_runs, sel.data());
      for (int u = 0; u < m; ++u) {
        const int t = sel[static_cast<std::size_t>(u)];
        // a = smaller id (history frame), b = partner.
        if (bv.image[t] == 0 && cq.id > bv.id[t]) {
          ba.push_back(bv.j[t]); bb.push_back(cq.i); bk.push_back(0);
        } else {
          ba.push_back(cq.i); bb.push_back(bv.j[t]); bk.push_back(bv.image[t]);
        }
      }
    }
    s.buf_a[tid] = std::move(ba);
    s.buf_b[tid] = std::move(bb);
    s.buf_k[tid] = std::move(bk);
  }
  // The new list reuses the old one's storage.
  PairList& np = pairs_;
  std::size_t total = 0;
  for (int t = 0; t < nth; ++t) total += s.buf_a[t].size();
  np.a.clear();
  np.b.clear();
  np.image.clear();
  np.a.reserve(total);
  np.b.reserve(total);
  np.image.reserve(total);
  for (int t = 0; t < nth; ++t) {
    np.a.insert(np.a.end(), s.buf_a[t].begin(), s.buf_a[t].end());
    np.b.insert(np.b.end(), s.buf_b[t].begin(), s.buf_b[t].end());
    np.image.insert(np.image.end(), s.buf_k[t].begin(), s.buf_k[t].end());
  }
  // 6. Carry histories over (see step 2).
  np.history.assign(np.a.size(), Vec3{});
  if (!s.old_b.empty() && s.by_generator) {
    const std::int32_t* os = s.old_start.data();
    const std::int32_t* oa = s.old_a.data();
    const std::int32_t* ob = s.old_b.data();
    const std::int32_t* order = resorted ? s.order.data() : nullptr;  // old index of new index k
    const std::int8_t* wrapped = s.wrap.data();                         // by old index
    const std::size_t m = np.a.size();
    // (a, b) as one key, for one comparison per kept history.
    s.old_key.resize(s.old_a.size());
    std::uint64_t* okey = s.old_key.data();
    const long n_kept = static_cast<long>(s.old_a.size());
#pragma omp parallel for schedule(static)
    for (long e = 0; e < n_kept; ++e) okey[e] = pair_key(oa[e], ob[e]);
    // The kept history of the pair `key` among those listed by particle og
    // (its index before the re-sort), or null. Without a branch per entry:
    // the groups are short (~2-4) and an early exit mispredicted.
    auto find = [&](std::int32_t og, std::uint64_t key) -> const Vec3* {
      std::int32_t hit = -1;
      for (std::int32_t e = os[og]; e < os[og + 1]; ++e) hit = okey[e] == key ? e : hit;
      return hit < 0 ? nullptr : &s.old_h[static_cast<std::size_t>(hit)];
    };
#pragma omp parallel for schedule(static)
    for (std::size_t q = 0; q < m; ++q) {
      const std::int32_t a = np.a[q], b = np.b[q];
      // The old list's generator of this pair: the same rule on the indices
      // before the re-sort (the smaller new index need not be the smaller
      // old one).
      const std::int32_t a0 = order ? order[a] : a, b0 = order ? order[b] : b;
      const std::int32_t g0 = PairList::generator_of(a0, b0, np.image[q]);
      const std::uint64_t key = pair_key(a, b);
      const Vec3* h = find(g0, key);
      if (h == nullptr && (wrapped[a0] != 0 || wrapped[b0] != 0)) h = find(g0 == a0 ? b0 : a0, key);
      if (h != nullptr) np.history[q] = *h;
    }
  } else if (!s.old_b.empty()) {
    const std::int32_t* os = s.old_start.data();
    const std::int32_t* ob = s.old_b.data();
    const std::size_t m = np.a.size();
#pragma omp parallel for schedule(static)
    for (std::size_t q = 0; q < m; ++q) {
      const std::int32_t a = np.a[q], b = np.b[q];
      for (std::int32_t e = os[a]; e < os[a + 1]; ++e) {
        if (ob[e] == b) {
          np.history[q] = s.old_h[e];
          break;
        }
      }
    }
  }
  np.resize_results();
  own_.invalidate();
  x_ref_ = p_.x;
  disk_torque_.assign(n, 0.0);
  for (int wi = 0; wi < kMaxWalls; ++wi) {
    if (wi < walls_.count()) wall_force_[wi].assign(n, Vec3{});
    else wall_force_[wi].clear();
  }
  wall_touch_.assign(n, 0xFF);  // indices changed: every wall entry may be nonzero
  ++rebuilds_;
  need_rebuild_ = false;
}

void Engine::ensure_ownership() {
  const int tn = omp_get_max_threads();
  if (own_.valid(tn)) return;
  own_.build(pairs_, static_cast<long>(p_.size()), tn);
  tail_static_ = false;
  exports_ready_ = false;
}

void Engine::forces_and_kick(double pair_dt, double wall_dt, double h, bool store, bool drift_next) {
  const long n = static_cast<long>(p_.size());
  ensure_thread_scratch();
  ensure_ownership();
  grow_tail();
#pragma omp parallel
  {
    // The scatter's accumulators start at +0 (the drift does this in step()).
#pragma omp for schedule(static)
    for (long i = 0; i < n; ++i) {
      p_.f[i] = Vec3{};
      p_.t[i] = Vec3{};
    }
    forces_body(pair_dt, wall_dt, h, store, drift_next);
  }
  after_forces(n, drift_next);
  if (!drift_next) trim_tail();
}

void Engine::after_forces(long n, bool drift_next) {
  exports_ready_ = false;
  if (!own_.valid(team_)) {
    own_.invalidate();
    tail_static_ = false;
    return;
  }
  tail_static_ = true;
  if (own_.rebalance(pairs_, n)) {
    tail_static_ = false;
    return;
  }
  // The particle loop wrote the next evaluation's exports (forces_body's
  // export_next) for the exports as they still are.
  if (drift_next && team_ > 1 && own_.ordered) {
    exports_ready_ = true;
    export_buffer_ = 1 - export_buffer_;
  }
}

// Thread tid's share of the copies across threads (engine/thread_ownership.hpp),
// before the barrier at the start of the pair loop when the last particle
// loop did not write them (exports_ready_): the x, v, w of its particles that
// other threads import, into its export buffer `buffer` (its own cache lines,
// which the importers then read).
void Engine::export_particles(int tid, int buffer) {
  ThreadOwnership::Work& f = own_.work[tid];
  const Vec3* x = p_.x.data();
  const Vec3* v = p_.v.data();
  const Vec3* w = p_.w.data();
  Vec3* ex = f.ex[buffer].data();
  Vec3* ev = f.ev[buffer].data();
  Vec3* ew = f.ew[buffer].data();
  for (std::size_t k = 0; k < f.exported.size(); ++k) {
    const std::int32_t i = f.exported[k];
    ex[k] = x[i];
    ev[k] = v[i];
    ew[k] = w[i];
  }
}

// After that barrier: thread tid's imports, from their owners' export
// buffers (x, v, w) and, unless the tail still holds them (tail_static_),
// the arrays (radius and species, never written between re-sorts), into its
// entries of the arrays' tail (grow_tail). The same values as the owners'
// arrays hold: the same bits.
void Engine::import_particles(int tid, int buffer) {
  const ThreadOwnership::Work& f = own_.work[tid];
  const long n = static_cast<long>(p_.size());
  Vec3* x = p_.x.data();
  Vec3* v = p_.v.data();
  Vec3* w = p_.w.data();
  double* radius = p_.radius.data();
  std::int32_t* species = p_.species.data();
  for (std::size_t e = 0; e < f.imported.size(); ++e) {
    const ThreadOwnership::Work& src = own_.work[f.import_thread[e]];
    const std::int32_t k = f.import_slot[e];
    const long j = n + f.import_base + static_cast<long>(e);
    x[j] = src.ex[buffer][k];
    v[j] = src.ev[buffer][k];
    w[j] = src.ew[buffer][k];
  }
  if (tail_static_) return;
  for (std::size_t e = 0; e < f.imported.size(); ++e) {
    const std::int32_t i = f.imported[e];
    const long j = n + f.import_base + static_cast<long>(e);
    radius[j] = radius[i];
    species[j] = species[i];
  }
}

void Engine::forces_body(double pair_dt, double wall_dt, double h, bool store, bool drift_next) {
  const long np = static_cast<long>(pairs_.size());
  const long n = static_cast<long>(p_.size());
  const int nw = walls_.count();
  const Vec3 g = cfg_.gravity;
  const double damp = cfg_.damping;
  // Raw pointers: the loops below are the hot path, and this spares the
  // compiler from reloading vector bounds after every store.
  const Vec3* x = p_.x.data();
  Vec3* v = p_.v.data();
  Vec3* w = p_.w.data();
  const double* radius = p_.radius.data();
  const std::int32_t* species = p_.species.data();
  const std::uint8_t* motion = p_.motion.data();
  Vec3* pf = p_.f.data();
  Vec3* pt = p_.t.data();
  // Every thread adds the forces and torques on its own particles
  // (engine/thread_ownership.hpp) into their accumulators (p_.f, p_.t, +0 on
  // entry), in pair order, so every sum is added in pair order whatever the
  // thread count. (Pairs that are apart contribute exact zeros, skipping
  // them changes no bit: an accumulator that starts at +0 never becomes -0.)
  const int tid = omp_get_thread_num(), tn = omp_get_num_threads();
  // Not valid only for a team other than the one ensure_ownership prepared
  // (it never is): then thread 0 evaluates every pair.
  const bool owned = own_.valid(tn) && own_.ordered;
  long p0 = n * tid / tn, p1 = n * (tid + 1) / tn;
  if (own_.valid(tn)) {
    p0 = own_.cut[tid];
    p1 = own_.cut[tid + 1];
  }
  double clock0 = tn > 1 ? omp_get_wtime() : 0.0;
  // Pair forces (engine/pair_kernel.hpp): xi for every pair, the contact law
  // for touching ones, scattered as above.
  PairKernelArgs args;
  point_at_list(args, pairs_);
  args.x = x;
  args.v = v;
  args.w = w;
  args.radius = radius;
  args.species = species;
  args.n_particles = n;
  args.prefetch = prefetching();
  args.table = table_.size() > 0 ? &table_.pair(0, 0) : nullptr;
  args.n_species = table_.size();
  args.rot_plus = rot_plus_;
  args.rot_minus = rot_minus_;
  args.dt = pair_dt;
  args.scatter_force = pf;
  args.scatter_torque = pt;
  args.own_lo = p0;
  args.own_hi = p1;
  args.scatter_all = tn == 1;
  args.store_results = store;
  if (tn == 1) {
    pair_fn_(args, 0, np);
  } else if (owned) {
    // Foreign pairs below this thread's own, its own, foreign pairs above,
    // every particle read from this thread's own particles or its imports,
    // the foreign ones on their own copy of their histories.
    //
    // The imports come from the owners' export buffers: written by the last
    // particle loop when it drifted the particles (exports_ready_; that
    // force evaluation's parallel region has ended, so no barrier is needed),
    // else here, before a barrier. Every thread sees the same
    // exports_ready_, so all or none meet the barrier.
    own_.prepare(pairs_, tid);
    if (!exports_ready_) {
      export_particles(tid, export_buffer_);
#pragma omp barrier
    }
    clock0 = omp_get_wtime();
    import_particles(tid, export_buffer_);
    ThreadOwnership::Work& f = own_.work[tid];
    PairKernelArgs fa = args;
    point_at_list(fa, f);
    fa.store_results = false;
    fa.prefetch = false;  // a few pairs at the cut
    if (f.below > 0) pair_fn_(fa, 0, f.below);
    // The own pairs, on their renumbered a and b: the list's arrays from the
    // range's first pair on, so that pair k of the call is list pair
    // pair_cut[tid] + k.
    const long q0 = own_.pair_cut[tid];
    PairKernelArgs oa = args;
    oa.a = f.own_a.data();
    oa.b = f.own_b.data();
    oa.image += q0;
    oa.force += q0;
    oa.nxf += q0;
    oa.history += q0;
    oa.overlap += q0;
    pair_fn_(oa, 0, own_.pair_cut[tid + 1] - q0);
    if (static_cast<long>(f.size()) > f.below) pair_fn_(fa, f.below, static_cast<long>(f.size()));
  } else if (tid == 0) {
    args.scatter_all = true;
    pair_fn_(args, 0, np);
  }
  if (tid == 0) team_ = tn;
  // No thread reads another's particles in its pairs, and each adds into its
  // own particles only: it goes on to them right away. Only when thread 0
  // evaluated every pair must the others wait for it.
  if (tn > 1 && !owned) {
#pragma omp barrier
  }
  if (tid == 0) pairs_done_clock_ = omp_get_wtime();
  // Wall contacts of this thread's particles, wall by wall, on packs
  // (engine/wall_kernel.hpp); each wall's list is in particle order.
  std::array<WallContacts, kMaxWalls>& wc = wall_contacts_[tid];
  wall_contacts(p0, p1, wall_dt, wc);
  std::array<long, kMaxWalls> next{};  // per wall: its next contact
  // With drift_next: the next step's drift, and its largest displacement.
  const RotZ spin = drift_next ? RotZ::angle(glued_omega_ * cfg_.dt) : RotZ{};
  double local_max_d2 = 0;
  // With drift_next on several threads: the next force evaluation's
  // exports, into the buffer its imports will read (the other one), as each
  // exported particle's x, v, w get their final values (after_forces).
  const bool export_next = drift_next && owned;
  ThreadOwnership::Work* exports = export_next ? &own_.work[tid] : nullptr;
  const int next_buffer = 1 - export_buffer_;
  std::size_t ek = 0;
  const std::size_t ne = export_next ? exports->exported.size() : 0;
  long next_export = ne > 0 ? exports->exported[0] : p1;
  // Per particle: walls, gravity, damping, half kick.
  // No barrier of its own: forces_body is always the last thing in its
  // parallel region, whose end is one.
  for (long i = p0; i < p1; ++i) {
    Vec3 f = pf[i], t = pt[i];  // the sum of its pairs, this thread's scatter
    const std::uint8_t m = motion[i];
    double disk_tz = 0;
    if (m == kFree) {
      // This particle's wall contacts, evaluated above, in wall order; the
      // springs and forces of contacts that ended are erased.
      const std::uint8_t was = wall_touch_[i];
      std::uint8_t now = 0;
      for (int wi = 0; wi < nw; ++wi) {
        using C = WallContacts;
        const C& c = wc[wi];
        const long e = next[wi];
        if (e < c.n && c.particle[e] == i) {
          next[wi] = e + 1;
          now |= static_cast<std::uint8_t>(1u << wi);
          const Vec3 F{c.out[C::FX][e], c.out[C::FY][e], c.out[C::FZ][e]};
          p_.wall_history[wi][i] = {c.out[C::HX][e], c.out[C::HY][e], c.out[C::HZ][e]};
          wall_force_[wi][i] = F;
          f += F;
          t += Vec3{c.out[C::TX][e], c.out[C::TY][e], c.out[C::TZ][e]};
          // cross(point, F).z reads only the point's x and y.
          const Vec3 point{c.out[C::PX][e], c.out[C::PY][e], 0.0};
          if (wall_rotates(walls_, wi, point)) disk_tz -= cross(point, F).z;
        } else if (was & (1u << wi)) {
          p_.wall_history[wi][i] = {};
          wall_force_[wi][i] = {};
        }
      }
      wall_touch_[i] = now;
      f += p_.mass[i] * g;
      if (damp != 0) f -= (damp * p_.mass[i]) * v[i];
      const Vec3 dv = (h * p_.inv_mass[i]) * f, dw = (h * p_.inv_inertia[i]) * t;
      const Vec3 vi = v[i] + dv, wi = w[i] + dw;
      if (drift_next) {
        // kick_and_drift, on the values in registers: the next step's half
        // kick (the same f and t), the drift, the accumulators zeroed.
        const Vec3 vn = vi + dv;
        v[i] = vn;
        w[i] = wi + dw;
        const Vec3 xn = p_.x[i] + cfg_.dt * vn;
        p_.x[i] = xn;
        p_.f[i] = Vec3{};
        p_.t[i] = Vec3{};
        local_max_d2 = std::max(local_max_d2, norm2(xn - x_ref_[i]));
      } else {
        p_.f[i] = f;
        p_.t[i] = t;
        v[i] = vi;
        w[i] = wi;
      }
    } else {
      // Glued particles move rigidly; what the free ones push on them is the
      // load on the disk (rotating group) or on the still floor.
      if (m == kGluedRot) disk_tz = cross(x[i], f).z + t.z;
      p_.f[i] = f;
      p_.t[i] = t;
    }
    disk_torque_[i] = disk_tz;
    if (drift_next && m != kFree) local_max_d2 = std::max(local_max_d2, kick_and_drift(i, cfg_.dt, h, spin));
    if (i == next_export) {
      exports->ex[next_buffer][ek] = p_.x[i];
      exports->ev[next_buffer][ek] = v[i];
      exports->ew[next_buffer][ek] = w[i];
      ++ek;
      next_export = ek < ne ? exports->exported[ek] : p1;
    }
  }
  if (drift_next) drift_max_d2_[tid] = local_max_d2;
  if (tn > 1 && own_.valid(tn)) own_.busy[tid] = omp_get_wtime() - clock0;
}


double Engine::wall_seconds_per_step(int reps) const {
  // The wall part of forces_body: the same kernel, into scratch lists, none
  // of the state written. The sum keeps the compiler from dropping the work.
  const long n = static_cast<long>(p_.size());
  std::vector<std::array<WallContacts, kMaxWalls>> scratch(static_cast<std::size_t>(omp_get_max_threads()));
  double sink = 0;
  const double t0 = omp_get_wtime();
  for (int r = 0; r < reps; ++r) {
#pragma omp parallel reduction(+ : sink)
    {
      const int tid = omp_get_thread_num(), tn = omp_get_num_threads();
      std::array<WallContacts, kMaxWalls>& wc = scratch[tid];
      wall_contacts(n * tid / tn, n * (tid + 1) / tn, cfg_.dt, wc);
      for (int wi = 0; wi < walls_.count(); ++wi)
        for (long e = 0; e < wc[wi].n; ++e) sink += wc[wi].out[WallContacts::FZ][e] + wc[wi].out[WallContacts::TZ][e];
    }
  }
  const double t = omp_get_wtime() - t0;
  volatile double keep = sink;
  (void)keep;
  return reps > 0 ? t / reps : 0.0;
}

EngineStats Engine::stats() const {
  EngineStats s;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    s.disk_torque += disk_torque_.empty() ? 0.0 : disk_torque_[i];
    if (p_.motion[i] != kFree) continue;
    ++s.free_particles;
    s.kinetic_energy += 0.5 * p_.mass[i] * norm2(p_.v[i]) + 0.5 * norm2(p_.w[i]) / p_.inv_inertia[i];
    for (int wi = 0; wi < walls_.count(); ++wi) {
      const WallTouch wt = touch_wall(walls_, wi, p_.x[i], p_.radius[i]);
      if (wt.xi > 0) {
        ++s.contacts;
        s.max_overlap_over_d = std::max(s.max_overlap_over_d, wt.xi / (2 * p_.radius[i]));
      }
    }
  }
  for (std::size_t q = 0; q < pairs_.size(); ++q) {
    if (pairs_.overlap[q] <= 0) continue;
    ++s.contacts;
    const double d = 2 * std::min(p_.radius[pairs_.a[q]], p_.radius[pairs_.b[q]]);
    s.max_overlap_over_d = std::max(s.max_overlap_over_d, pairs_.overlap[q] / d);
  }
  return s;
}

namespace {
template <class V> std::size_t bytes_of(const V& v) { return v.capacity() * sizeof(typename V::value_type); }
}  // namespace

std::size_t Engine::memory_bytes() const {
  std::size_t b = bytes_of(p_.id) + bytes_of(p_.species) + bytes_of(p_.motion) + bytes_of(p_.radius) +
                  bytes_of(p_.mass) + bytes_of(p_.inv_mass) + bytes_of(p_.inv_inertia) + bytes_of(p_.x) +
                  bytes_of(p_.v) + bytes_of(p_.w) + bytes_of(p_.f) + bytes_of(p_.t) + bytes_of(x_ref_) +
                  bytes_of(disk_torque_) + bytes_of(wall_touch_);
  for (const auto& h : p_.wall_history) b += bytes_of(h);
  for (const auto& h : wall_force_) b += bytes_of(h);
  b += bytes_of(pairs_.a) + bytes_of(pairs_.b) + bytes_of(pairs_.image) + bytes_of(pairs_.history) +
       bytes_of(pairs_.force) + bytes_of(pairs_.nxf) + bytes_of(pairs_.overlap) + own_.bytes();
  for (const auto& per_thread : wall_contacts_)
    for (const auto& c : per_thread) b += c.bytes();
  return b;
}

HealthReport Engine::health(double max_overlap_over_d, double escape_radius, double escape_z) const {
  HealthReport h;
  auto fail = [&](std::size_t i, const std::string& what) {
    std::ostringstream os;
    os.precision(6);
    os << what << " for particle id " << p_.id[i] << " at t = " << time_ << " s (step " << steps_ << "), position ("
       << p_.x[i].x << ", " << p_.x[i].y << ", " << p_.x[i].z << ") m";
    h.ok = false;
    h.message = os.str();
    h.particle_id = p_.id[i];
  };
  for (std::size_t i = 0; i < p_.size() && h.ok; ++i) {
    const Vec3 &x = p_.x[i], &v = p_.v[i], &w = p_.w[i];
    if (!std::isfinite(x.x + x.y + x.z + v.x + v.y + v.z + w.x + w.y + w.z)) {
      fail(i, "non-finite position/velocity (likely cause: time step too large for the stiffness)");
    } else if (p_.motion[i] == kFree &&
               (x.x * x.x + x.y * x.y > escape_radius * escape_radius || x.z < -escape_z * 0.1 || x.z > escape_z)) {
      fail(i, "particle escaped the cell (likely cause: time step too large, or overlapping insertion)");
    }
  }
  for (std::size_t q = 0; q < pairs_.size() && h.ok; ++q) {
    const int a = pairs_.a[q], b = pairs_.b[q];
    const double d = 2 * std::min(p_.radius[a], p_.radius[b]);
    const double limit = max_overlap_over_d;
    if (pairs_.overlap[q] > limit * d) {
      std::ostringstream os;
      os << "overlap " << pairs_.overlap[q] / d << " d between particles " << p_.id[a] << " and " << p_.id[b]
         << " exceeds the limit " << limit
         << " d (likely cause: time step too large or particles too soft for the load)";
      fail(a, os.str());
    }
  }
  return h;
}

std::string Engine::digest() const {
  const std::size_t n = p_.size();
  std::vector<std::int32_t> by_id(n);
  for (std::size_t i = 0; i < n; ++i) by_id[i] = static_cast<std::int32_t>(i);
  std::sort(by_id.begin(), by_id.end(), [&](int u, int v) { return p_.id[u] < p_.id[v]; });
  // Positions are hashed in a canonical frame: a particle's wedge wrap depends
  // only on where it is, so the lab-frame state is already canonical.
  Fnv1a h;
  h.add_value(steps_);
  for (int i : by_id) {
    h.add_value(p_.id[i]);
    h.add_value(p_.x[i]); h.add_value(p_.v[i]); h.add_value(p_.w[i]);
    for (int wi = 0; wi < walls_.count(); ++wi) h.add_value(p_.wall_history[wi][i]);
  }
  std::vector<std::pair<std::uint64_t, Vec3>> hist;
  for (std::size_t q = 0; q < pairs_.size(); ++q)
    if (!(pairs_.history[q] == Vec3{})) hist.emplace_back(pair_key(p_.id[pairs_.a[q]], p_.id[pairs_.b[q]]), pairs_.history[q]);
  std::sort(hist.begin(), hist.end(), [](const auto& u, const auto& v) { return u.first < v.first; });
  for (const auto& [k, v] : hist) { h.add_value(k); h.add_value(v); }
  return h.hex();
}

namespace {
void put_vec3(DataBundle& b, const std::string& name, const std::vector<Vec3>& v) {
  auto& d = b.f64[name];
  d.resize(3 * v.size());
  for (std::size_t i = 0; i < v.size(); ++i) { d[3 * i] = v[i].x; d[3 * i + 1] = v[i].y; d[3 * i + 2] = v[i].z; }
}
std::vector<Vec3> get_vec3(const DataBundle& b, const std::string& name) {
  const auto& d = b.doubles(name);
  std::vector<Vec3> v(d.size() / 3);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = {d[3 * i], d[3 * i + 1], d[3 * i + 2]};
  return v;
}
template <class T, class U>
std::vector<T> cast_vec(const std::vector<U>& u) { return std::vector<T>(u.begin(), u.end()); }
}  // namespace

DataBundle Engine::save() const {
  static_assert(sizeof(Vec3) == 3 * sizeof(double));
  DataBundle b;
  b.i64["engine/id"] = p_.id;
  b.i64["engine/species"] = cast_vec<std::int64_t>(p_.species);
  b.u8["engine/motion"] = p_.motion;
  b.f64["engine/radius"] = p_.radius;
  b.f64["engine/mass"] = p_.mass;
  b.f64["engine/inv_mass"] = p_.inv_mass;
  b.f64["engine/inv_inertia"] = p_.inv_inertia;
  put_vec3(b, "engine/x", p_.x);
  put_vec3(b, "engine/v", p_.v);
  put_vec3(b, "engine/w", p_.w);
  put_vec3(b, "engine/f", p_.f);
  put_vec3(b, "engine/t", p_.t);
  for (int wi = 0; wi < kMaxWalls; ++wi) put_vec3(b, "engine/wall_history_" + std::to_string(wi), p_.wall_history[wi]);
  put_vec3(b, "engine/x_ref", x_ref_);
  b.i64["engine/pair_a"] = cast_vec<std::int64_t>(pairs_.a);
  b.i64["engine/pair_b"] = cast_vec<std::int64_t>(pairs_.b);
  b.i64["engine/pair_image"] = cast_vec<std::int64_t>(pairs_.image);
  put_vec3(b, "engine/pair_history", pairs_.history);
  put_vec3(b, "engine/pair_force", pairs_.force);
  put_vec3(b, "engine/pair_nxf", pairs_.nxf);
  b.f64["engine/pair_overlap"] = pairs_.overlap;
  b.f64["engine/disk_torque"] = disk_torque_;
  for (int wi = 0; wi < kMaxWalls; ++wi) put_vec3(b, "engine/wall_force_" + std::to_string(wi), wall_force_[wi]);
  std::vector<double> walls;
  for (const auto& fl : walls_.floors) { walls.push_back(fl.omega_inner); walls.push_back(fl.omega_outer); }
  for (const auto& c : walls_.cylinders) walls.push_back(c.omega);
  b.f64["engine/wall_omega"] = walls;
  b.f64["engine/scalars"] = {glued_omega_, time_, cfg_.damping, cfg_.dt};
  b.i64["engine/counters"] = {steps_, rebuilds_, need_rebuild_ ? 1 : 0, have_forces_ ? 1 : 0};
  return b;
}

void Engine::restore(const DataBundle& b) {
  prefetch_tuner_.restart();  // other particles, another memory order
  Particles p;
  p.id = b.ints("engine/id");
  p.species = cast_vec<std::int32_t>(b.ints("engine/species"));
  p.motion = b.bytes("engine/motion");
  p.radius = b.doubles("engine/radius");
  p.mass = b.doubles("engine/mass");
  p.inv_mass = b.doubles("engine/inv_mass");
  p.inv_inertia = b.doubles("engine/inv_inertia");
  p.x = get_vec3(b, "engine/x");
  p.v = get_vec3(b, "engine/v");
  p.w = get_vec3(b, "engine/w");
  p.f = get_vec3(b, "engine/f");
  p.t = get_vec3(b, "engine/t");
  for (int wi = 0; wi < kMaxWalls; ++wi) p.wall_history[wi] = get_vec3(b, "engine/wall_history_" + std::to_string(wi));
  const std::size_t n = p.id.size();
  if (p.x.size() != n || p.radius.size() != n || p.motion.size() != n)
    throw std::runtime_error("engine state: inconsistent particle arrays");
  p_ = std::move(p);
  x_ref_ = get_vec3(b, "engine/x_ref");
  PairList pl;
  pl.a = cast_vec<std::int32_t>(b.ints("engine/pair_a"));
  pl.b = cast_vec<std::int32_t>(b.ints("engine/pair_b"));
  pl.image = cast_vec<std::int8_t>(b.ints("engine/pair_image"));
  pl.history = get_vec3(b, "engine/pair_history");
  pl.force = get_vec3(b, "engine/pair_force");
  // n x f_t of the last step; checkpoints written before it was stored carry
  // the torques instead, which the engine never reads back (the next step
  // recomputes every pair): zeros do.
  if (b.f64.count("engine/pair_nxf")) pl.nxf = get_vec3(b, "engine/pair_nxf");
  else pl.nxf.assign(pl.a.size(), Vec3{});
  pl.overlap = b.doubles("engine/pair_overlap");
  for (std::size_t q = 0; q < pl.a.size(); ++q)
    if (pl.a[q] < 0 || pl.b[q] < 0 || static_cast<std::size_t>(pl.a[q]) >= n || static_cast<std::size_t>(pl.b[q]) >= n)
      throw std::runtime_error("engine state: pair index out of range");
  const std::size_t np = pl.a.size();
  if (pl.b.size() != np || pl.image.size() != np || pl.history.size() != np || pl.force.size() != np ||
      pl.nxf.size() != np || pl.overlap.size() != np)
    throw std::runtime_error("engine state: inconsistent pair arrays");
  pairs_ = std::move(pl);
  own_.invalidate();
  disk_torque_ = b.doubles("engine/disk_torque");
  for (int wi = 0; wi < kMaxWalls; ++wi) wall_force_[wi] = get_vec3(b, "engine/wall_force_" + std::to_string(wi));
  for (int wi = 0; wi < walls_.count(); ++wi)
    if (wall_force_[wi].size() != n) wall_force_[wi].assign(n, Vec3{});
  wall_touch_.assign(n, 0xFF);
  const auto& wo = b.doubles("engine/wall_omega");
  std::size_t k = 0;
  for (auto& fl : walls_.floors) { fl.omega_inner = wo.at(k++); fl.omega_outer = wo.at(k++); }
  for (auto& c : walls_.cylinders) c.omega = wo.at(k++);
  const auto& sc = b.doubles("engine/scalars");
  glued_omega_ = sc.at(0);
  time_ = sc.at(1);
  cfg_.damping = sc.at(2);
  cfg_.dt = sc.at(3);
  const auto& ct = b.ints("engine/counters");
  steps_ = ct.at(0);
  rebuilds_ = ct.at(1);
  need_rebuild_ = ct.at(2) != 0;
  have_forces_ = ct.at(3) != 0;
}

}  // namespace shz
