#include "engine/thread_ownership.hpp"

#include <algorithm>

namespace shz {

namespace {
// Force evaluations recorded before the cuts may move. Each thread's median
// time is compared, so that the odd step in which the hypervisor stops a
// vCPU for milliseconds does not move them.
constexpr std::size_t kBalanceSteps = 64;
// Below this ratio of the slowest thread's median to the mean the cuts stay.
constexpr double kBalanceTolerance = 1.01;
// Cost-model weight of a particle (its walls, kick and drift), in units of
// one listed pair: ~13 against ~11 ns on the hard anchor.
constexpr double kParticleWeight = 1.2;
}  // namespace

void ThreadOwnership::build(const PairList& pl, long n, int tn) {
  const long np = static_cast<long>(pl.size());
  if (static_cast<int>(cut.size()) != tn + 1 || n != n_) {
    std::vector<double> cost(static_cast<std::size_t>(n), kParticleWeight);
    for (long q = 0; q < np && tn > 1; ++q) cost[pl.generator(q)] += 1.0;
    double total = 0;
    for (double c : cost) total += c;
    cut.assign(tn + 1, n);
    cut[0] = 0;
    double below = 0;
    int t = 1;
    for (long i = 0; i < n && t < tn; ++i) {
      while (t < tn && below >= total * t / tn) cut[t++] = i;
      below += cost[i];
    }
    n_ = n;
  }
  threads = tn;
  busy.assign(tn, 0.0);
  samples_.clear();
  assign_pairs(pl);
}

void ThreadOwnership::Work::clear() {
  for (auto* v : {&own_a, &own_b, &q, &a, &b}) v->clear();
  for (auto* v : {&history, &force, &nxf}) v->clear();
  image.clear();
  overlap.clear();
  below = 0;
  own_filled = false;
}

void ThreadOwnership::reset_work(int tn) {
  work.resize(static_cast<std::size_t>(tn));
  for (Work& f : work) f.clear();
  halo.clear(tn);
}

void ThreadOwnership::assign_pairs(const PairList& pl) {
  const long np = static_cast<long>(pl.size());
  const int tn = threads;
  pair_cut.assign(tn + 1, np);
  pair_cut[0] = 0;
  reset_work(tn);
  ordered = true;
  if (tn == 1) return;  // one thread: every pair its own
  int t = 1;
  std::int32_t last_g = 0;
  for (long q = 0; q < np; ++q) {
    const std::int32_t g = pl.generator(q);
    if (g < last_g) {
      // Not in generator order (a restored list the engine did not build):
      // thread 0 evaluates every pair (Engine::pair_loop).
      ordered = false;
      pair_cut.assign(tn + 1, np);
      pair_cut[0] = 0;
      reset_work(tn);
      return;
    }
    last_g = g;
    while (t < tn && g >= cut[t]) pair_cut[t++] = q;
    // g's owner is t - 1: the last range whose start is at most g.
    const std::int32_t other = g == pl.a[q] ? pl.b[q] : pl.a[q];
    const long to = owner(other);
    if (to != t - 1) {
      work[to].q.push_back(static_cast<std::int32_t>(q));
      halo.want(static_cast<int>(to), g);   // its foreign pair reads g
      halo.want(t - 1, other);              // g's owner's own pair reads other
    }
  }
  halo.build(n_, [this](std::int32_t i) { return static_cast<int>(owner(i)); });
  for (int k = 0; k < tn; ++k) {
    Work& f = work[k];
    const std::size_t m = f.size();
    f.below = std::lower_bound(f.q.begin(), f.q.end(), pair_cut[k]) - f.q.begin();
    f.a.resize(m);
    f.b.resize(m);
    f.image.resize(m);
    f.history.resize(m);
    f.overlap.resize(m);
    for (std::size_t e = 0; e < m; ++e) {
      const std::int32_t q = f.q[e];
      f.a[e] = local_index(k, pl.a[q]);
      f.b[e] = local_index(k, pl.b[q]);
      f.image[e] = pl.image[q];
      f.history[e] = pl.history[q];
      f.overlap[e] = pl.overlap[q];
    }
    f.force.assign(m, Vec3{});
    f.nxf.assign(m, Vec3{});
  }
}

void ThreadOwnership::prepare(const PairList& pl, int tid) {
  Work& f = work[tid];
  if (f.own_filled) return;
  const long q0 = pair_cut[tid], q1 = pair_cut[tid + 1];
  f.own_a.resize(static_cast<std::size_t>(q1 - q0));
  f.own_b.resize(static_cast<std::size_t>(q1 - q0));
  for (long q = q0; q < q1; ++q) {
    f.own_a[q - q0] = local_index(tid, pl.a[q]);
    f.own_b[q - q0] = local_index(tid, pl.b[q]);
  }
  f.own_filled = true;
}

namespace {
// Cuts that divide the total of the ranges' costs evenly (cost taken as
// uniform within each range), moved half-way to damp the timing noise.
std::vector<long> even_cuts(const std::vector<long>& cut, const std::vector<double>& cost, long n) {
  const int tn = static_cast<int>(cost.size());
  double sum = 0;
  for (double c : cost) sum += c;
  std::vector<long> next(cut);
  if (!(sum > 0) || *std::max_element(cost.begin(), cost.end()) * tn < kBalanceTolerance * sum) return next;
  int t = 0;
  double below = 0;  // cost of ranges 0 .. t-1
  for (int k = 1; k < tn; ++k) {
    const double target = sum * k / tn;
    while (t < tn - 1 && below + cost[t] < target) below += cost[t++];
    const long len = cut[t + 1] - cut[t];
    const double frac = cost[t] > 0 ? (target - below) / cost[t] : 0.0;
    const long x = cut[t] + static_cast<long>(std::clamp(frac, 0.0, 1.0) * static_cast<double>(len));
    next[k] = (cut[k] + x) / 2;
  }
  for (int k = 1; k < tn; ++k) next[k] = std::clamp(next[k], next[k - 1], n);
  return next;
}
}  // namespace

bool ThreadOwnership::rebalance(const PairList& pl, long n) {
  const int tn = threads;
  if (tn < 2 || n != n_) return false;
  samples_.insert(samples_.end(), busy.begin(), busy.end());
  const std::size_t steps = samples_.size() / tn;
  if (steps < kBalanceSteps) return false;
  std::vector<double> median(tn), one(steps);
  for (int t = 0; t < tn; ++t) {
    for (std::size_t s = 0; s < steps; ++s) one[s] = samples_[s * tn + t];
    std::nth_element(one.begin(), one.begin() + steps / 2, one.end());
    median[t] = one[steps / 2];
  }
  samples_.clear();
  std::vector<long> next = even_cuts(cut, median, n);
  if (next == cut) return false;
  cut.swap(next);
  assign_pairs(pl);
  return true;
}

std::size_t ThreadOwnership::bytes() const {
  std::size_t b = halo.bytes();
  for (const auto& f : work)
    b += (f.own_a.capacity() + f.own_b.capacity() + f.q.capacity() + f.a.capacity() + f.b.capacity()) *
             sizeof(std::int32_t) +
         f.image.capacity() + (f.history.capacity() + f.force.capacity() + f.nxf.capacity()) * sizeof(Vec3) +
         f.overlap.capacity() * sizeof(double);
  return b + (samples_.capacity() + busy.capacity()) * sizeof(double);
}

}  // namespace shz
