#pragma once
// The DEM engine: velocity-Verlet integration of translation and rotation,
// Verlet pair list with displacement-triggered rebuilds, periodic wedge,
// walls, glued (prescribed-motion) particles. It knows nothing about shear
// cells: a driver hands it walls, a wedge and the disk's angular velocity.
#include <optional>
#include <string>

#include "contact/pair_params.hpp"
#include "core/data_bundle.hpp"
#include "engine/candidate_filter.hpp"
#include "engine/pair_kernel.hpp"
#include "engine/pair_list.hpp"
#include "engine/prefetch_tuner.hpp"
#include "engine/particles.hpp"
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
  // (PairKernelArgs::prefetch): speed only, no bit changes. -1 (the
  // default): decided by timing the pair loop both ways on the bed at hand,
  // again every 20 000 steps and after a restore (engine/prefetch_tuner.hpp,
  // which says why); n >= 0: always from n particles on (0: always), never
  // below.
  long prefetch_from = -1;
};

struct EngineStats {
  double kinetic_energy = 0;   // translational + rotational, free particles
  long contacts = 0;           // particle-particle + particle-wall contacts with xi > 0
  double max_overlap_over_d = 0;  // max xi / (2 R_min of the pair)
  double disk_torque = 0;      // z-torque exerted by the material on everything rotating with the disk
  long free_particles = 0;
};

// Wall-clock seconds spent in the parts of step(), summed since the last
// reset_phase_times(). Thread 0's clock: a part includes the wait at the
// barrier that closes it. Walls are not a part of their own (they are fused
// into the particle loop); Engine::wall_seconds_per_step measures them apart.
struct PhaseTimes {
  double drift = 0;       // half kick + drift + displacement check
  double neighbour = 0;   // pair-list rebuilds (wrap, sort, binning, list)
  // On several threads the two loops overlap (no barrier between them):
  // pairs ends when thread 0 ends its pair loop, particles when the last
  // thread ends its particle loop.
  double pairs = 0;       // pair contact loop (contact law, new histories)
  double particles = 0;   // walls, gravity, second half kick
  long steps = 0;
  double total() const { return drift + neighbour + pairs + particles; }
};

struct HealthReport {
  bool ok = true;
  std::string message;
  std::int64_t particle_id = -1;
};

class Engine {
 public:
  Engine(Particles particles, WallSet walls, Wedge wedge, PairTable table, EngineConfig cfg);

  // One step; run(n): n steps. Afterwards the per-pair results of the last
  // force evaluation (PairList force and nxf, for_each_contact) are current.
  // Within run(n) the steps before the last do not store them where nothing
  // reads them (one thread: every pair; see PairKernelArgs::store_results):
  // that saves 48 B of stores per touching pair and step, and changes no bit
  // of the trajectory.
  // Within run(n) the steps before the last also do the next step's first
  // half kick and drift in their particle loop (one pass over the particles
  // and one barrier less per step, the same operations on every particle),
  // so between them the particles' x and v are not at a whole step.
  void step() { advance(true, false); }
  void run(long n) { for (long k = 0; k < n; ++k) advance(k + 1 == n, k + 1 < n); }

  // Driver controls.
  WallSet& walls() { return walls_; }
  const WallSet& walls() const { return walls_; }
  void set_glued_omega(double om) { glued_omega_ = om; }
  double glued_omega() const { return glued_omega_; }
  void set_damping(double d) { cfg_.damping = d; }
  // Changes to particles (e.g. gluing) must be followed by invalidate().
  Particles& particles_mut() { return p_; }
  void invalidate() { need_rebuild_ = true; }

  const Particles& particles() const { return p_; }
  const PairList& pairs() const { return pairs_; }
  const Wedge& wedge() const { return wedge_; }
  const EngineConfig& config() const { return cfg_; }
  double time() const { return time_; }
  long steps() const { return steps_; }
  long rebuilds() const { return rebuilds_; }
  PairKernel pair_kernel() const { return kernel_; }  // resolved (never Auto)
  // Whether the next pair loop prefetches (EngineConfig::prefetch_from), and
  // the timing trial behind it where it is tuned.
  bool prefetching() const {
    if (cfg_.prefetch_from >= 0) return static_cast<long>(p_.size()) >= cfg_.prefetch_from;
    return prefetch_tuner_.current();
  }
  const PrefetchTuner& prefetch_tuner() const { return prefetch_tuner_; }
  // Takes over a trial run elsewhere on the same bed (shearzone bench runs
  // it before the timed steps, then restores the bed: restore() forgets it).
  void adopt_prefetch_trial(const PrefetchTuner& t) { prefetch_tuner_ = t; }

  EngineStats stats() const;
  const PhaseTimes& phase_times() const { return phase_; }
  void reset_phase_times() { phase_ = {}; }
  // Seconds per step of the wall contacts alone (plane/cylinder tests and the
  // contact law for every free particle), replayed `reps` times on the
  // current state without changing it, on the current thread team.
  double wall_seconds_per_step(int reps) const;
  std::size_t memory_bytes() const;  // heap held by particle, pair and scratch arrays
  HealthReport health(double max_overlap_over_d, double escape_radius, double escape_z) const;
  std::string digest() const;  // hash of x, v, w and all contact histories, in id order

  // Full state, bit-exact: restoring it continues the identical trajectory.
  DataBundle save() const;
  void restore(const DataBundle& b);

  // Contacts of the last step (for analysis): force on a, branch ends.
  template <class F> void for_each_contact(F&& f) const;

 private:
  void rebuild();
  // Pair forces (tangential springs advanced by pair_dt), then per particle:
  // walls (springs advanced by wall_dt), gravity, damping and the
  // half kick v += h F / m. forces_and_kick opens a parallel region;
  // forces_body is its content, to be called by every thread of a team as the
  // last work of the region (its last loop has no barrier of its own).
  // store: write every pair's force and nxf (PairKernelArgs::store_results).
  // drift_next: also the next step's first half kick and drift (run()).
  void forces_and_kick(double pair_dt, double wall_dt, double h, bool store, bool drift_next = false);
  void forces_body(double pair_dt, double wall_dt, double h, bool store, bool drift_next = false);
  // The first half kick and drift of particle i (step()'s drift loop, and
  // the particle loop with drift_next); returns its squared displacement
  // since the last rebuild.
  double kick_and_drift(long i, double dt, double h, const RotZ& spin);
  // Thread tid's copies across threads in forces_body (engine.cpp), through
  // the owners' export buffer `buffer`: its exports (unless the last
  // particle loop wrote them), then its imports.
  void export_particles(int tid, int buffer);
  void import_particles(int tid, int buffer);
  void ensure_forces();
  void ensure_thread_scratch();  // wall_contacts_ for every thread of the next team
  void ensure_ownership();       // own_ for the next team (serial, before the parallel region)
  void grow_tail();              // the imports' tail of the particle arrays (engine.cpp)
  void trim_tail();
  // Serial, after every force evaluation: own_ invalidated if it was not
  // made for the team that ran (team_), else the tail marked as holding the
  // imports' radius and species, the cuts rebalanced, and whether the next
  // evaluation's exports are written (exports_ready_).
  void after_forces(long n, bool drift_next);
  // The wall kernel (engine/wall_kernel.hpp) for particles [p0, p1) and every wall, into out.
  void wall_contacts(long p0, long p1, double wall_dt, std::array<WallContacts, kMaxWalls>& out) const;
  void advance(bool store_pair_results, bool drift_next);

  Particles p_;
  WallSet walls_;
  Wedge wedge_;
  PairTable table_;
  EngineConfig cfg_;
  PairList pairs_;
  std::vector<Vec3> x_ref_;
  std::vector<double> disk_torque_;   // per particle, last step
  std::array<std::vector<Vec3>, kMaxWalls> wall_force_;  // per wall and particle, last step (analysis)
  // Bit w set: particle may touch wall w (its wall_force_ / wall_history may be
  // nonzero). Clear bits let the wall loop skip rewriting zeros every step.
  std::vector<std::uint8_t> wall_touch_;
  // Which thread owns which particles and pairs in forces_body
  // (engine/thread_ownership.hpp); ensure_ownership builds it for the next
  // team when the list, the particles or the team changed.
  ThreadOwnership own_;
  // The team size of the last force evaluation (forces_body). When own_
  // was not made for it, its foreign pairs were not evaluated and their
  // copies of the histories are stale: after_forces invalidates own_.
  int team_ = 0;
  PhaseTimes phase_;
  double pairs_done_clock_ = 0;  // thread 0's clock when its pair loop ended
  PrefetchTuner prefetch_tuner_;  // with prefetch_from = -1; fed the pair loop's times by advance()
  RotZ rot_plus_, rot_minus_;
  PairKernel kernel_ = PairKernel::Scalar;
  PairKernelFn pair_fn_ = nullptr;
  WallKernelFn wall_fn_ = nullptr;
  CandidateFilterFn filter_fn_ = nullptr;  // the neighbour search's test, with the pair kernel's width
  std::vector<std::array<WallContacts, kMaxWalls>> wall_contacts_;  // per thread and wall (forces_body)
  double glued_omega_ = 0;
  double time_ = 0;
  long steps_ = 0;
  long rebuilds_ = 0;
  bool need_rebuild_ = true;
  // The last particle loop also drifted (drift_next): the next advance()
  // starts at its forces; drift_max_d2_[thread] is its largest squared
  // displacement since the last rebuild.
  bool drifted_ = false;
  std::vector<double> drift_max_d2_;
  bool have_forces_ = false;
  // The imports' tail (grow_tail) holds their radius and species for own_
  // as it is: the threads copy only x, v, w into it.
  bool tail_static_ = false;
  // The owners' export buffer (ThreadOwnership::Work::ex) the next force
  // evaluation's imports read, and whether the last particle loop has
  // already written it (with drift_next, own_ unchanged since): then that
  // evaluation needs no export and no barrier. Cleared by after_forces,
  // rebuild and ensure_ownership's build, which change the particles or the
  // exports.
  int export_buffer_ = 0;
  bool exports_ready_ = false;

};

// Calls f(i, j, force_on_i, a_point, b_point) for every touching pair (j = index
// of the partner, b = its image position) and f(i, -1, force, centre, contact
// point) for every wall contact.
template <class F>
void Engine::for_each_contact(F&& f) const {
  for (std::size_t q = 0; q < pairs_.size(); ++q) {
    if (pairs_.overlap[q] <= 0) continue;
    const int a = pairs_.a[q], b = pairs_.b[q];
    const RotZ r = wedge_.rotation(pairs_.image[q]);
    f(a, b, pairs_.force[q], p_.x[a], r(p_.x[b]));
  }
  const int nf = static_cast<int>(walls_.floors.size());
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (p_.motion[i] != static_cast<std::uint8_t>(Motion::Free)) continue;
    for (int wi = 0; wi < walls_.count(); ++wi) {
      const WallTouch t = wi < nf ? walls_.floors[wi].touch(p_.x[i], p_.radius[i])
                                  : walls_.cylinders[wi - nf].touch(p_.x[i], p_.radius[i]);
      if (t.xi <= 0) continue;
      f(static_cast<int>(i), -1, wall_force_[wi][i], p_.x[i], t.point);
    }
  }
}

}  // namespace shz
