#include "engine/engine.hpp"

#include <omp.h>

#include <algorithm>
#include <stdexcept>
#include <unordered_map>

#include "engine/cell_grid.hpp"
#include "engine/history_carry.hpp"
#include "engine/locality_order.hpp"
#include "engine/pair_search.hpp"
#include "engine/verlet.hpp"

namespace shz {

namespace {
constexpr std::uint8_t kFree = static_cast<std::uint8_t>(Motion::Free);
constexpr std::uint8_t kGluedRot = static_cast<std::uint8_t>(Motion::GluedRotating);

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

Engine::Engine(Particles particles, WallSet walls, Wedge wedge, PairTable table, EngineConfig cfg)
    : walls_(std::move(walls)), wedge_(wedge), table_(std::move(table)), cfg_(cfg), profile_(cfg.prefetch_from) {
  if (walls_.count() > kMaxWalls) throw std::invalid_argument("engine: too many walls");
  st_.p = std::move(particles);
  kernels_.kind = resolve_pair_kernel(cfg_.kernel);
  kernels_.pair = pair_kernel_function(kernels_.kind);
  kernels_.wall = wall_kernel_function(kernels_.kind);
  kernels_.filter = candidate_filter_function(kernels_.kind);
}

void Engine::ensure_team() {
  const int tn = omp_get_max_threads();
  if (scratch_.size() < static_cast<std::size_t>(tn)) scratch_.resize(static_cast<std::size_t>(tn));
  if (!own_.valid(tn)) own_.build(st_.pairs, static_cast<long>(st_.p.size()), tn);
}

void Engine::ensure_forces() {
  if (st_.have_forces) return;
  if (st_.need_rebuild) rebuild();
  // Forces only: zero-length kick, wall springs not advanced.
  forces({cfg_.dt, 0.0, 0.0, true, false});
  st_.have_forces = true;
}

// Inlined into both loops that open steps (out of line it was a call per particle).
[[gnu::always_inline]] inline double Engine::open_step(long i, double dt, double h, const RotZ& spin) {
  Particles& p = st_.p;
  const std::uint8_t m = p.motion[i];
  Vec3 x = p.x[i];
  if (m == kFree) {
    verlet::FreeParticle s{x, p.v[i], p.w[i]};
    verlet::open_step(s, verlet::half_kick(h, p.inv_mass[i], p.inv_inertia[i], p.f[i], p.t[i]), dt);
    p.v[i] = s.v;
    p.w[i] = s.w;
    p.x[i] = x = s.x;
  } else if (m == kGluedRot) {
    x = spin(x);
    p.x[i] = x;
    p.v[i] = rigid_rotation_velocity(st_.glued_omega, x);
    p.w[i] = {0, 0, st_.glued_omega};
  }
  // Used: now the accumulators of the pair loop's scatter.
  p.f[i] = Vec3{};
  p.t[i] = Vec3{};
  return norm2(x - st_.x_ref[i]);
}

void Engine::run_steps(long n) {
  if (!ranked()) {
    for (long k = 0; k < n; ++k) advance(k + 1 == n, k + 1 < n);
    return;
  }
  if (n <= 0) return;
  run_ranked(n);
  collect(Collect::All);
}

void Engine::run_distributed(long n) {
  if (!ranked()) {
    run_steps(n);
    return;
  }
  if (n > 0) run_ranked(n);
}

void Engine::run_ranked(long n) {
  resume_part();
  if (!spread_) {
    domain_->scatter(st_, walls_.count());
    particles_replaced();
    spread_ = true;
  }
  // Every step whole (no drift fused into the particle loop): the ghosts'
  // new x, v, w arrive between the drift and the forces.
  for (long k = 0; k < n; ++k) advance_ranked(k + 1 == n);
}

void Engine::collect(Collect where) {
  if (!ranked() || !spread_) return;
  if (where == Collect::All) {
    resume_part();
    domain_->gather(st_, walls_.count());
    spread_ = false;
    particles_replaced();
    return;
  }
  if (root_view_) return;  // collected since the last run, on every rank alike
  EngineState whole;
  domain_->gather_to_root(st_, walls_.count(), whole);
  root_view_ = true;
  if (!domain_->is_root()) return;
  local_ = std::make_unique<EngineState>(std::move(st_));
  st_ = std::move(whole);
}

void Engine::resume_part() {
  root_view_ = false;
  if (!local_) return;
  // The driver's control between runs (set_glued_omega) applies to the part.
  local_->glued_omega = st_.glued_omega;
  st_ = std::move(*local_);
  local_.reset();
}

void Engine::require_whole_everywhere(const char* what) const {
  if (spread_)
    throw std::logic_error(std::string("engine: ") + what + " while the cell is distributed over the ranks; collect(All) first");
}

void Engine::particles_replaced() {
  own_.invalidate();
  wall_touch_.assign(st_.p.size(), 0xFF);
}

void Engine::advance_ranked(bool store) {
  ensure_forces();
  Particles& p = st_.p;
  const double dt = cfg_.dt;
  const double h = 0.5 * dt;
  const long n = static_cast<long>(p.size());
  const RotZ spin = RotZ::angle(st_.glued_omega * dt);
  const double half_skin2 = 0.25 * cfg_.skin * cfg_.skin;
  ensure_team();
  StepClocks& clock = profile_.clock;
  clock.start = omp_get_wtime();
  // The ghosts drift too (on partial forces); their owners' values replace
  // them before anything reads them.
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) open_step(i, dt, h, spin);
  domain_->exchange_ghosts(p);
  double max_d2 = 0;
#pragma omp parallel for schedule(static) reduction(max : max_d2)
  for (long i = 0; i < n; ++i) max_d2 = std::max(max_d2, norm2(p.x[i] - st_.x_ref[i]));
  max_d2 = domain_->max_all(max_d2);  // exact: every rank takes the one-process decision
  clock.drifted = omp_get_wtime();
  const ForceStep fs{dt, dt, h, store, false};
  if (max_d2 > half_skin2 || st_.need_rebuild) {
    clock.rebuild = omp_get_wtime();
    rebuild();
    clock.rebuilt = omp_get_wtime();
    forces(fs);
    profile_.step_done(omp_get_wtime(), true);
  } else {
    own_.halo.grow_tail(p);
#pragma omp parallel
    forces_body(fs);
    profile_.step_done(omp_get_wtime(), false);
    after_forces(false);
    own_.halo.trim_tail(p);
  }
  ++st_.steps;
  st_.time = static_cast<double>(st_.steps) * dt;
}

void Engine::rebuild_ranked() {
  Particles& p = st_.p;
  std::vector<std::int8_t> wrap;
  wrap_into_wedge(p, wedge_, wrap);
  // The touching pairs' springs by their ids: particles change ranks and
  // indices here, ids do not (the one-process KeptHistories carries by index).
  std::vector<KeptSpring> springs;
  for (std::size_t q = 0; q < st_.pairs.size(); ++q) {
    if (st_.pairs.history[q] == Vec3{}) continue;
    const int a = st_.pairs.a[q];
    springs.push_back({p.id[a], p.id[st_.pairs.b[q]], wedge_.rotation(wrap[a])(st_.pairs.history[q])});
  }
  double r_max = 0;
  for (double R : p.radius) r_max = std::max(r_max, R);
  const double cell = 2 * domain_->max_all(r_max) + cfg_.skin;
  const bool resorted = st_.rebuilds % std::max(1, cfg_.sort_every) == 0;
  domain_->redistribute(p, springs, resorted, cell);
  WedgeImages images;
  wedge_images(p.x, wedge_, cell, images);
  const CellGrid grid = domain_->search_grid(p.x, images.x, cell);
  PairList& pl = st_.pairs;
  search_pairs(p, images, cell, cfg_.skin, kernels_.filter, pl, &grid);
  // Only the pairs touching an owned particle: in the one-process list's order.
  std::size_t m = 0;
  for (std::size_t q = 0; q < pl.a.size(); ++q) {
    if (!domain_->owned(static_cast<std::size_t>(pl.a[q])) && !domain_->owned(static_cast<std::size_t>(pl.b[q])))
      continue;
    pl.a[m] = pl.a[q];
    pl.b[m] = pl.b[q];
    pl.image[m] = pl.image[q];
    ++m;
  }
  pl.a.resize(m);
  pl.b.resize(m);
  pl.image.resize(m);
  std::unordered_map<std::uint64_t, Vec3> by_ids;
  by_ids.reserve(springs.size());
  auto key = [](std::int64_t ia, std::int64_t ib) {
    return (static_cast<std::uint64_t>(ia) << 32) | static_cast<std::uint64_t>(ib);
  };
  for (const KeptSpring& k : springs) by_ids[key(k.id_a, k.id_b)] = k.h;
  pl.history.assign(m, Vec3{});
  for (std::size_t q = 0; q < m; ++q) {
    const auto it = by_ids.find(key(p.id[pl.a[q]], p.id[pl.b[q]]));
    if (it != by_ids.end()) pl.history[q] = it->second;
  }
}

void Engine::advance(bool store, bool drift_next) {
  ensure_forces();
  Particles& p = st_.p;
  const double dt = cfg_.dt;
  const double h = 0.5 * dt;
  const long n = static_cast<long>(p.size());
  const RotZ spin = RotZ::angle(st_.glued_omega * dt);
  const double half_skin2 = 0.25 * cfg_.skin * cfg_.skin;
  double max_d2 = 0;
  ensure_team();
  StepClocks& clock = profile_.clock;
  clock.start = clock.drifted = omp_get_wtime();
  const bool drifted = drifted_;
  if (drifted) {
    // The last particle loop opened this step already: its displacements.
    for (const ThreadScratch& s : scratch_) max_d2 = std::max(max_d2, s.drift_max_d2);
    drifted_ = false;
  }
  if (drift_next)
    for (ThreadScratch& s : scratch_) s.drift_max_d2 = 0;  // each thread of the team writes its own
  own_.halo.grow_tail(p);
  const ForceStep fs{dt, dt, h, store, drift_next};
  if (drifted) {
    if (!(max_d2 > half_skin2 || st_.need_rebuild)) {
#pragma omp parallel
      forces_body(fs);
    }
  } else {
    // One parallel region per step unless the list must be rebuilt: drift,
    // then (every thread sees the reduced displacement after the loop's
    // barrier) the forces right away or, outside the region, rebuild + forces.
#pragma omp parallel
    {
#pragma omp for schedule(static) reduction(max : max_d2)
      for (long i = 0; i < n; ++i) {
        const double d2 = open_step(i, dt, h, spin);
        if (d2 > max_d2) max_d2 = d2;
      }
#pragma omp master
      clock.drifted = omp_get_wtime();
      if (!(max_d2 > half_skin2 || st_.need_rebuild)) forces_body(fs);
    }
  }
  if (max_d2 > half_skin2 || st_.need_rebuild) {
    clock.rebuild = omp_get_wtime();
    own_.halo.trim_tail(p);
    rebuild();
    clock.rebuilt = omp_get_wtime();
    forces(fs);
    profile_.step_done(omp_get_wtime(), true);
  } else {
    profile_.step_done(omp_get_wtime(), false);
    after_forces(drift_next);
    if (!drift_next) own_.halo.trim_tail(p);
  }
  drifted_ = drift_next;
  ++st_.steps;
  st_.time = static_cast<double>(st_.steps) * dt;
}

void Engine::rebuild() {
  Particles& p = st_.p;
  own_.invalidate();  // the particles move to new indices, some turn with the wedge
  if (ranked()) {
    rebuild_ranked();
  } else {
    rebuild_one();
  }
  const std::size_t n = p.size();
  st_.pairs.resize_results();
  st_.x_ref = p.x;
  st_.disk_torque.assign(n, 0.0);
  for (int wi = 0; wi < kMaxWalls; ++wi) {
    if (wi < walls_.count()) st_.wall_force[wi].assign(n, Vec3{});
    else st_.wall_force[wi].clear();
  }
  wall_touch_.assign(n, 0xFF);  // indices changed: every wall entry may be nonzero
  ++st_.rebuilds;
  st_.need_rebuild = false;
}

void Engine::rebuild_one() {
  Particles& p = st_.p;
  std::vector<std::int8_t> wrap;
  wrap_into_wedge(p, wedge_, wrap);
  KeptHistories kept;
  kept.keep(st_.pairs, wrap, wedge_);
  double r_max = 0;
  for (double R : p.radius) r_max = std::max(r_max, R);
  const double cell = 2 * r_max + cfg_.skin;
  // Re-sorted by cell now and then, for memory locality.
  const bool resorted = st_.rebuilds % std::max(1, cfg_.sort_every) == 0;
  std::vector<std::int32_t> order;
  if (resorted) {
    locality_order(p.x, CellGrid::around(p.x, cell), order);
    p.permute(order);
    kept.renumber(order);
  }
  WedgeImages images;
  wedge_images(p.x, wedge_, cell, images);
  search_pairs(p, images, cell, cfg_.skin, kernels_.filter, st_.pairs);
  kept.carry_to(st_.pairs, resorted ? &order : nullptr, wrap);
}

void Engine::forces(const ForceStep& fs) {
  Particles& p = st_.p;
  const long n = static_cast<long>(p.size());
  ensure_team();
  own_.halo.grow_tail(p);
#pragma omp parallel
  {
    // The scatter's accumulators start at +0 (open_step does this in a step).
#pragma omp for schedule(static)
    for (long i = 0; i < n; ++i) {
      p.f[i] = Vec3{};
      p.t[i] = Vec3{};
    }
    forces_body(fs);
  }
  after_forces(fs.drift_next);
  if (!fs.drift_next) own_.halo.trim_tail(p);
}

void Engine::after_forces(bool drift_next) {
  if (!own_.valid(team_)) {
    own_.invalidate();
    return;
  }
  if (own_.rebalance(st_.pairs, static_cast<long>(st_.p.size()))) return;  // a new halo
  // The particle loop wrote the next evaluation's exports (for the exports
  // as they still are).
  own_.halo.exchanged(drift_next && team_ > 1 && own_.ordered);
}

// Every thread adds the forces and torques on its own particles
// (engine/thread_ownership.hpp) into their accumulators (+0 on entry), in
// pair order, so every sum is added in pair order whatever the thread count.
// (Pairs that are apart contribute exact zeros; skipping them changes no
// bit: an accumulator that starts at +0 never becomes -0.)
void Engine::forces_body(const ForceStep& fs) {
  const long n = static_cast<long>(st_.p.size());
  const int tid = omp_get_thread_num(), tn = omp_get_num_threads();
  // Not the team own_ was built for (team_ says why that can happen): the
  // particles split evenly, thread 0 evaluates every pair.
  const bool owned = own_.valid(tn) && own_.ordered;
  long p0 = n * tid / tn, p1 = n * (tid + 1) / tn;
  if (own_.valid(tn)) {
    p0 = own_.cut[tid];
    p1 = own_.cut[tid + 1];
  }
  double clock0 = tn > 1 ? omp_get_wtime() : 0.0;
  pair_loop(tid, tn, owned, p0, p1, fs, clock0);
  if (tid == 0) team_ = tn;
  // No thread reads another's particles in its pairs, and each adds into its
  // own particles only: it goes on to them right away. Only when thread 0
  // evaluated every pair must the others wait for it.
  if (tn > 1 && !owned) {
#pragma omp barrier
  }
  if (tid == 0) profile_.clock.pairs_done = omp_get_wtime();
  particle_loop(tid, owned, p0, p1, fs);
  if (tn > 1 && own_.valid(tn)) own_.busy[tid] = omp_get_wtime() - clock0;
}

// The pair kernel (engine/pair_kernel.hpp) on this thread's pairs: xi for
// every pair, the contact law for touching ones, scattered into its own
// particles' accumulators.
void Engine::pair_loop(int tid, int tn, bool owned, long p0, long p1, const ForceStep& fs, double& clock0) {
  Particles& p = st_.p;
  PairList& pl = st_.pairs;
  const long np = static_cast<long>(pl.size());
  const long n = static_cast<long>(p.size());
  PairKernelArgs args;
  point_at_list(args, pl);
  args.x = p.x.data();
  args.v = p.v.data();
  args.w = p.w.data();
  args.radius = p.radius.data();
  args.species = p.species.data();
  args.n_particles = n;
  args.prefetch = profile_.prefetch(n);
  args.table = table_.size() > 0 ? &table_.pair(0, 0) : nullptr;
  args.n_species = table_.size();
  args.rot_plus = wedge_.rotation(+1);
  args.rot_minus = wedge_.rotation(-1);
  args.dt = fs.pair_dt;
  args.scatter_force = p.f.data();
  args.scatter_torque = p.t.data();
  args.own_lo = p0;
  args.own_hi = p1;
  args.scatter_all = tn == 1;
  args.store_results = fs.store;
  if (tn == 1) {
    kernels_.pair(args, 0, np);
    return;
  }
  if (!owned) {
    if (tid == 0) {
      args.scatter_all = true;
      kernels_.pair(args, 0, np);
    }
    return;
  }
  // Foreign pairs below this thread's own, its own, foreign pairs above,
  // every particle read from its own or its imports, the foreign pairs on
  // their own copy of their histories. The imports' exports were written by
  // the last particle loop (exports_ready: its parallel region has ended, no
  // barrier is needed) or are written here, before a barrier; every thread
  // sees the same flag, so all or none meet the barrier.
  own_.prepare(pl, tid);
  Halo& halo = own_.halo;
  if (!halo.exports_ready()) {
    halo.export_from(tid, p);
#pragma omp barrier
  }
  clock0 = omp_get_wtime();
  halo.import_into(tid, p);
  ThreadOwnership::Work& f = own_.work[tid];
  PairKernelArgs fa = args;
  point_at_list(fa, f);
  fa.store_results = false;
  fa.prefetch = false;  // a few pairs at the cut
  if (f.below > 0) kernels_.pair(fa, 0, f.below);
  // The own pairs, on their renumbered a and b: the list's arrays from the
  // range's first pair on, so that pair k of the call is list pair q0 + k.
  const long q0 = own_.pair_cut[tid];
  PairKernelArgs oa = args;
  oa.a = f.own_a.data();
  oa.b = f.own_b.data();
  oa.image += q0;
  oa.force += q0;
  oa.nxf += q0;
  oa.history += q0;
  oa.overlap += q0;
  kernels_.pair(oa, 0, own_.pair_cut[tid + 1] - q0);
  if (static_cast<long>(f.size()) > f.below) kernels_.pair(fa, f.below, static_cast<long>(f.size()));
}

// Per particle of [p0, p1): its wall contacts, gravity, damping, the half
// kick that closes the step and, with drift_next, the next step's opening.
// No barrier of its own: forces_body is always the last work of its
// parallel region, whose end is one.
void Engine::particle_loop(int tid, bool owned, long p0, long p1, const ForceStep& fs) {
  Particles& p = st_.p;
  const int nw = walls_.count();
  const Vec3 g = cfg_.gravity;
  const double damp = cfg_.damping, dt = cfg_.dt, h = fs.h;
  const bool drift_next = fs.drift_next;
  // Raw pointers: the hot path, and the compiler need not reload vector
  // bounds after every store.
  Vec3* x = p.x.data();
  Vec3* v = p.v.data();
  Vec3* w = p.w.data();
  const std::uint8_t* motion = p.motion.data();
  Vec3* pf = p.f.data();
  Vec3* pt = p.t.data();
  ThreadScratch& ts = scratch_[tid];
  // Each wall's contacts are listed in particle order.
  std::array<WallContacts, kMaxWalls>& wc = ts.walls;
  wall_contacts(kernels_.wall, walls_, p, table_, fs.wall_dt, p0, p1, wc);
  std::array<long, kMaxWalls> next{};  // per wall: its next contact
  const RotZ spin = drift_next ? RotZ::angle(st_.glued_omega * dt) : RotZ{};
  double local_max_d2 = 0;
  // With drift_next on several threads: the next evaluation's exports, as
  // each exported particle's x, v, w get their final values.
  Halo::ExportCursor exports = drift_next && owned ? own_.halo.next_exports(tid) : Halo::ExportCursor{};
  for (long i = p0; i < p1; ++i) {
    Vec3 f = pf[i], t = pt[i];  // the sum of its pairs, this thread's scatter
    const std::uint8_t m = motion[i];
    double disk_tz = 0;
    if (m == kFree) {
      // Its wall contacts, in wall order; the springs and forces of contacts
      // that ended are erased.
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
          p.wall_history[wi][i] = {c.out[C::HX][e], c.out[C::HY][e], c.out[C::HZ][e]};
          st_.wall_force[wi][i] = F;
          f += F;
          t += Vec3{c.out[C::TX][e], c.out[C::TY][e], c.out[C::TZ][e]};
          // cross(point, F).z reads only the point's x and y.
          const Vec3 point{c.out[C::PX][e], c.out[C::PY][e], 0.0};
          if (walls_.moves_at(wi, point)) disk_tz -= cross(point, F).z;
        } else if (was & (1u << wi)) {
          p.wall_history[wi][i] = {};
          st_.wall_force[wi][i] = {};
        }
      }
      wall_touch_[i] = now;
      f += p.mass[i] * g;
      if (damp != 0) f -= (damp * p.mass[i]) * v[i];
      const verlet::HalfKick k = verlet::half_kick(h, p.inv_mass[i], p.inv_inertia[i], f, t);
      verlet::FreeParticle s{x[i], v[i], w[i]};
      verlet::kick(s, k);
      if (drift_next) {
        // The next step's opening, on the same forces (open_step's, on the
        // values in registers); the accumulators zeroed for its pair loop.
        verlet::open_step(s, k, dt);
        x[i] = s.x;
        pf[i] = Vec3{};
        pt[i] = Vec3{};
        local_max_d2 = std::max(local_max_d2, norm2(s.x - st_.x_ref[i]));
      } else {
        pf[i] = f;
        pt[i] = t;
      }
      v[i] = s.v;
      w[i] = s.w;
    } else {
      // Glued particles move rigidly; what the free ones push on them is the
      // load on the disk (rotating group) or on the still floor.
      if (m == kGluedRot) disk_tz = cross(x[i], f).z + t.z;
      pf[i] = f;
      pt[i] = t;
    }
    st_.disk_torque[i] = disk_tz;
    if (drift_next && m != kFree) local_max_d2 = std::max(local_max_d2, open_step(i, dt, h, spin));
    exports.offer(i, x[i], v[i], w[i]);
  }
  if (drift_next) ts.drift_max_d2 = local_max_d2;
}

double Engine::wall_seconds_per_step(int reps) const {
  return wall_contacts_seconds(kernels_.wall, walls_, st_.p, table_, cfg_.dt, reps);
}

std::size_t Engine::memory_bytes() const {
  std::size_t b = state_bytes(st_) + wall_touch_.capacity() + own_.bytes();
  if (local_) b += state_bytes(*local_);
  for (const ThreadScratch& s : scratch_)
    for (const WallContacts& c : s.walls) b += c.bytes();
  return b;
}

void Engine::restore(const DataBundle& b) {
  profile_.restart_trial();  // other particles, another memory order
  restore_state(b, st_, walls_, cfg_.damping, cfg_.dt);
  spread_ = root_view_ = false;  // the whole cell on this process; the next ranked run scatters it
  local_.reset();
  particles_replaced();
}

}  // namespace shz
