#pragma once
// Where an engine's steps spend their time, and what it tunes from that: the
// wall-clock seconds of each phase of a step (for shearzone bench), and
// whether the pair loop prefetches (engine/prefetch_tuner.hpp). Timing only:
// nothing here changes a bit of the trajectory.
#include "engine/prefetch_tuner.hpp"

namespace shz {

// Wall-clock seconds spent in the phases of the steps, summed since the last
// reset. Thread 0's clock: a phase includes the wait at the barrier that
// closes it. Walls are no phase of their own (they are fused into the
// particle loop); Engine::wall_seconds_per_step measures them apart.
struct PhaseTimes {
  double drift = 0;      // half kick + drift + displacement check
  double neighbour = 0;  // pair-list rebuilds (wrap, sort, binning, list)
  // On several threads the two loops overlap (no barrier between them):
  // pairs ends when thread 0 ends its pair loop, particles when the last
  // thread ends its particle loop.
  double pairs = 0;      // pair contact loop (contact law, new histories)
  double particles = 0;  // walls, gravity, second half kick
  long steps = 0;
  double total() const { return drift + neighbour + pairs + particles; }
};

// The clock readings of one step, taken by the engine as it goes.
struct StepClocks {
  double start = 0;       // the step begins
  double drifted = 0;     // its drift ended (= start when the last step's particle loop drifted)
  double rebuild = 0;     // its rebuild began (steps with a rebuild)
  double rebuilt = 0;     // its rebuild ended
  double pairs_done = 0;  // thread 0 ended its pair loop
};

class EngineProfile {
 public:
  // prefetch_from: EngineConfig::prefetch_from (-1: tuned).
  explicit EngineProfile(long prefetch_from = -1) : prefetch_from_(prefetch_from) {}

  // Whether the next pair loop, over n particles, prefetches.
  bool prefetch(long n) const { return prefetch_from_ >= 0 ? n >= prefetch_from_ : tuner_.current(); }
  long prefetch_from() const { return prefetch_from_; }
  bool tunes() const { return prefetch_from_ < 0; }
  const PrefetchTuner& tuner() const { return tuner_; }
  // A trial run elsewhere on the same bed (shearzone bench runs it before
  // its timed steps, on a copy of the state it then restores).
  void adopt_trial(const PrefetchTuner& t) { tuner_ = t; }
  // Other particles, another memory order (a restored state): a new trial.
  void restart_trial() { tuner_.restart(); }

  const PhaseTimes& phases() const { return phase_; }
  void reset_phases() { phase_ = {}; }

  StepClocks clock;
  // Adds the step of `clock`, which ended at `end`, to the phases; the pair
  // loop of a step without a rebuild also to the tuner's trial (a rebuild's
  // passes over memory would weigh on the loop after it).
  void step_done(double end, bool rebuilt) {
    phase_.drift += clock.drifted - clock.start;
    ++phase_.steps;
    if (rebuilt) {
      phase_.neighbour += clock.rebuilt - clock.rebuild;
      phase_.pairs += clock.pairs_done - clock.rebuilt;
    } else {
      phase_.pairs += clock.pairs_done - clock.drifted;
      if (tunes()) tuner_.record(clock.pairs_done - clock.drifted);
    }
    phase_.particles += end - clock.pairs_done;
  }

 private:
  PhaseTimes phase_;
  PrefetchTuner tuner_;
  long prefetch_from_ = -1;
};

}  // namespace shz
