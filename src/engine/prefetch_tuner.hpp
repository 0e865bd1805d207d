#pragma once
// Whether the pair loop prefetches the particles' data ahead of itself
// (PairKernelArgs::prefetch), decided by timing the pair loop both ways on
// the bed at hand. The prefetch changes no bit, only the speed, and whether
// it pays depends on the bed, the CPU and the machine's load more than on
// the particle count, so no fixed threshold fits (docs/performance.md,
// "The pair loop").
//
// A trial first lets kBlock pair loops pass untimed (the first ones after a
// restore run on cold caches), then times kBlocks blocks of kBlock pair
// loops in the order on, off, off, on, on, off, ... (so that a steady drift
// of the machine's speed weighs on both alike) and keeps the faster by
// their summed times. A new trial follows every kRetuneAfter pair loops
// (the bed's packing and memory order drift), and the engine starts one
// whenever it restores a state; not after every re-sort, which would spend
// a large share of the loops at the slower setting.
namespace shz {

class PrefetchTuner {
 public:
  static constexpr int kBlock = 8;
  static constexpr int kBlocks = 8;  // a multiple of 4: as many blocks each way, in pairs
  static constexpr int kTrialCalls = kBlock * (kBlocks + 1);  // the untimed block first
  static constexpr long kRetuneAfter = 20000;  // pair loops after a trial, until the next

  // Begins a new trial (the last decision is forgotten).
  void restart() {
    calls_ = 0;
    seconds_[0] = seconds_[1] = 0.0;
    timed_[0] = timed_[1] = 0;
    since_ = 0;
  }
  bool tuned() const { return calls_ >= kTrialCalls; }
  // What the next pair loop uses: during a trial, off in the untimed block,
  // then on, off, off, on, on, off, ... block by block; after it, the
  // faster.
  bool current() const {
    if (tuned()) return decided_;
    const int block = calls_ / kBlock;
    return block > 0 && ((block - 1) % 4 == 0 || (block - 1) % 4 == 3);
  }
  // The pair loop just run with current() took this long.
  void record(double seconds) {
    if (tuned()) {
      if (++since_ >= kRetuneAfter) restart();
      return;
    }
    if (calls_ >= kBlock) {
      const int k = current() ? 1 : 0;
      seconds_[k] += seconds;
      ++timed_[k];
    }
    ++calls_;
    if (tuned()) decided_ = seconds_[1] < seconds_[0];
  }
  // Mean seconds per timed pair loop of the last (or current) trial, with
  // and without the prefetch (0 before any).
  double mean_seconds(bool prefetch) const {
    const int k = prefetch ? 1 : 0;
    return timed_[k] > 0 ? seconds_[k] / timed_[k] : 0.0;
  }

 private:
  int calls_ = 0;
  double seconds_[2] = {0.0, 0.0};  // [0] without, [1] with
  int timed_[2] = {0, 0};
  long since_ = 0;  // pair loops since the trial ended
  bool decided_ = false;
};

}  // namespace shz
