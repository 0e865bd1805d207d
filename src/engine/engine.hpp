#pragma once
// The DEM engine: velocity-Verlet integration of translation and rotation,
// Verlet pair list with displacement-triggered rebuilds, periodic wedge,
// walls, glued (prescribed-motion) particles. It knows nothing about shear
// cells: a driver hands it walls, a wedge and the disk's angular velocity.
//
// The engine orchestrates; the building blocks do the work
// (docs/architecture.md, "The engine"): the list's build (pair_search,
// history_carry), the pair and wall kernels, the threads' ownership and
// halo (thread_ownership, halo), the integrator (verlet), the state and its
// checkpoints (engine_state), diagnostics and the profile.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "contact/pair_params.hpp"
#include "core/data_bundle.hpp"
#include "engine/candidate_filter.hpp"
#include "engine/diagnostics.hpp"
#include "engine/engine_state.hpp"
#include "engine/pair_kernel.hpp"
#include "engine/pair_list.hpp"
#include "engine/particles.hpp"
#include "engine/profile.hpp"
#include "engine/rank_domain.hpp"
#include "engine/thread_ownership.hpp"
#include "engine/wall_kernel.hpp"
#include "geometry/walls.hpp"
#include "geometry/wedge.hpp"

namespace shz {

struct EngineConfig {
  double dt = 1e-5;
  double skin = 3e-4;          // Verlet skin [m]
  Vec3 gravity{0, 0, -9.81};
  double damping = 0;          // background viscous damping rate [1/s] (preparation only)
  int sort_every = 20;         // re-sort particles by cell every this many rebuilds
  // SIMD width of the pair loop (engine/pair_kernel.hpp): speed only, every
  // choice gives the same bits. Auto: the widest this CPU supports.
  PairKernel kernel = PairKernel::Auto;
  // Whether the pair loop prefetches the particles' data ahead of itself
  // (speed only, no bit changes): -1, timed both ways on the bed at hand
  // (engine/prefetch_tuner.hpp); n >= 0: from n particles on (0: always).
  long prefetch_from = -1;
};

class Engine {
 public:
  Engine(Particles particles, WallSet walls, Wedge wedge, PairTable table, EngineConfig cfg);

  // One step; run(n): n steps. Afterwards the per-pair results of the last
  // force evaluation (PairList force and nxf, for_each_contact) are current.
  // Within run(n) the steps before the last skip storing them where nothing
  // reads them (PairKernelArgs::store_results), and do the next step's first
  // half kick and drift in their particle loop (engine/verlet.hpp), so
  // between them x and v are not at a whole step. Neither changes a bit.
  void step() { run_steps(1); }
  void run(long n) { run_steps(n); }

  // The cell split over MPI ranks (engine/rank_domain.hpp; null or one rank:
  // this process alone). run(n) scatters the whole cell over the ranks and
  // gathers it back on every rank. run_distributed(n) leaves each rank with
  // its part (owned particles, ghosts, their pairs): until collect(), the
  // accessors below see that part, not the cell. collect(Root) builds the
  // whole cell on rank 0 only, for reading (the next run goes on from every
  // rank's part, no message); collect(All) on every rank, which may then
  // change it (particles_mut). Without ranks both are run(n) and no-ops.
  enum class Collect { Root, All };
  void run_distributed(long n);
  void collect(Collect where);
  void set_rank_domain(std::shared_ptr<RankDomain> d) { domain_ = std::move(d); }
  bool ranked() const { return domain_ && domain_->ranks() > 1; }
  // Whether this process's accessors see the whole cell (always without ranks).
  bool whole_here() const { return !spread_ || local_ != nullptr; }

  // Driver controls.
  WallSet& walls() { return walls_; }
  const WallSet& walls() const { return walls_; }
  void set_glued_omega(double om) { st_.glued_omega = om; }
  double glued_omega() const { return st_.glued_omega; }
  void set_damping(double d) { cfg_.damping = d; }
  // Changes to particles (e.g. gluing) must be followed by invalidate().
  // Not while the cell is distributed (throws std::logic_error): collect(All).
  Particles& particles_mut() {
    require_whole_everywhere("particles_mut");
    return st_.p;
  }
  void invalidate() {
    require_whole_everywhere("invalidate");
    st_.need_rebuild = true;
  }

  const Particles& particles() const { return st_.p; }
  const PairList& pairs() const { return st_.pairs; }
  const Wedge& wedge() const { return wedge_; }
  const EngineConfig& config() const { return cfg_; }
  double time() const { return st_.time; }
  long steps() const { return st_.steps; }
  long rebuilds() const { return st_.rebuilds; }
  PairKernel pair_kernel() const { return kernels_.kind; }  // resolved (never Auto)
  // Phase times and the prefetch's tuning (engine/profile.hpp).
  const EngineProfile& profile() const { return profile_; }
  EngineProfile& profile() { return profile_; }
  bool prefetching() const { return profile_.prefetch(static_cast<long>(st_.p.size())); }  // the next pair loop

  EngineStats stats() const { return state_stats(st_, walls_); }
  HealthReport health(double max_overlap_over_d, double escape_radius, double escape_z) const {
    return state_health(st_, max_overlap_over_d, escape_radius, escape_z);
  }
  // Seconds per step of the wall contacts alone (plane/cylinder tests and the
  // contact law for every free particle), replayed `reps` times on the
  // current state without changing it, on the current thread team.
  double wall_seconds_per_step(int reps) const;
  std::size_t memory_bytes() const;  // heap held by particle, pair and scratch arrays
  std::string digest() const { return state_digest(st_, walls_.count()); }

  // Full state, bit-exact: restoring it continues the identical trajectory.
  DataBundle save() const { return save_state(st_, walls_, cfg_.damping, cfg_.dt); }
  void restore(const DataBundle& b);

  // Contacts of the last step (for analysis): force on a, branch ends.
  template <class F> void for_each_contact(F&& f) const;

 private:
  // One force evaluation's parameters: the springs advance by pair_dt and
  // wall_dt, the half kick is h F/m; store: every pair's force and nxf are
  // written; drift_next: the particle loop also opens the next step.
  struct ForceStep {
    double pair_dt = 0, wall_dt = 0, h = 0;
    bool store = true, drift_next = false;
  };
  // The kernels of one SIMD width (EngineConfig::kernel, resolved).
  struct Kernels {
    PairKernel kind = PairKernel::Scalar;
    PairKernelFn pair = nullptr;
    WallKernelFn wall = nullptr;
    CandidateFilterFn filter = nullptr;  // the neighbour search's test
  };
  // Per thread of the team, reused from step to step.
  struct ThreadScratch {
    std::array<WallContacts, kMaxWalls> walls;  // the wall kernel's results
    double drift_max_d2 = 0;  // with drift_next: the largest squared displacement since the last rebuild
  };

  void run_steps(long n);
  // run_distributed's steps: every rank continues on its part.
  void run_ranked(long n);
  // Back from collect(Root) on rank 0: its part replaces the whole view.
  void resume_part();
  void require_whole_everywhere(const char* what) const;
  void advance(bool store_pair_results, bool drift_next);
  // One step on this rank's owned particles and ghosts (ranked()): drift,
  // ghosts from their owners, the rebuild decided over all ranks, forces.
  void advance_ranked(bool store_pair_results);
  // The particle arrays were replaced (scatter, gather, restore): the
  // threads' ownership and the wall-touch flags no longer fit them.
  void particles_replaced();
  void rebuild();
  void rebuild_one();     // the list's build on this process's particles
  void rebuild_ranked();  // rebuild()'s steps with the ranks' redistribution between them
  void ensure_forces();
  void ensure_team();  // scratch and ownership for the next team (serial, before its parallel region)
  // forces opens a parallel region; forces_body is its content, for every
  // thread of a team, as the region's last work (its last loop ends at the
  // region's barrier). after_forces: serial, after every evaluation.
  void forces(const ForceStep& fs);
  void forces_body(const ForceStep& fs);
  void pair_loop(int tid, int tn, bool owned, long p0, long p1, const ForceStep& fs, double& clock0);
  void particle_loop(int tid, bool owned, long p0, long p1, const ForceStep& fs);
  void after_forces(bool drift_next);
  // The first half of a step for particle i; returns its squared
  // displacement since the last rebuild.
  double open_step(long i, double dt, double h, const RotZ& spin);

  WallSet walls_;
  Wedge wedge_;
  PairTable table_;
  EngineConfig cfg_;
  EngineState st_;
  // Bit w set: particle may touch wall w (its wall force and spring may be
  // nonzero). Clear bits let the particle loop skip rewriting zeros.
  std::vector<std::uint8_t> wall_touch_;
  // Which thread owns which particles and pairs, and their halo; built for
  // the next team when the list, the particles or the team changed.
  ThreadOwnership own_;
  // The team size of the last force evaluation. A team other than the one
  // own_ was built for (a run inside another parallel region, whose nested
  // team has one thread) had thread 0 evaluate every pair: own_'s copies of
  // the foreign pairs' histories are stale, and after_forces drops it.
  int team_ = 0;
  std::vector<ThreadScratch> scratch_;
  EngineProfile profile_;
  Kernels kernels_;
  // The last particle loop opened the next step already (drift_next): the
  // next advance() starts at its forces.
  bool drifted_ = false;
  std::shared_ptr<RankDomain> domain_;
  // Ranked: st_ holds this rank's part (after run_distributed), or, on rank
  // 0 after collect(Root), the whole cell while local_ keeps its part.
  bool spread_ = false;
  bool root_view_ = false;  // collect(Root) since the last run (every rank)
  std::unique_ptr<EngineState> local_;
};

// Calls f(i, j, force_on_i, a_point, b_point) for every touching pair (j = index
// of the partner, b = its image position) and f(i, -1, force, centre, contact
// point) for every wall contact.
template <class F>
void Engine::for_each_contact(F&& f) const {
  const Particles& p = st_.p;
  const PairList& pl = st_.pairs;
  for (std::size_t q = 0; q < pl.size(); ++q) {
    if (pl.overlap[q] <= 0) continue;
    const int a = pl.a[q], b = pl.b[q];
    const RotZ r = wedge_.rotation(pl.image[q]);
    f(a, b, pl.force[q], p.x[a], r(p.x[b]));
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.motion[i] != static_cast<std::uint8_t>(Motion::Free)) continue;
    for (int wi = 0; wi < walls_.count(); ++wi) {
      const WallTouch t = walls_.touch(wi, p.x[i], p.radius[i]);
      if (t.xi <= 0) continue;
      f(static_cast<int>(i), -1, st_.wall_force[wi][i], p.x[i], t.point);
    }
  }
}

}  // namespace shz
