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
  if (static_cast<int>(particle_cut.size()) != tn + 1 || particle_cut.back() != n) particle_cut = cut;
  threads = tn;
  busy_pairs.assign(tn, 0.0);
  busy_particles.assign(tn, 0.0);
  samples_.clear();
  assign_pairs(pl);
}

void ThreadOwnership::assign_pairs(const PairList& pl) {
  const long np = static_cast<long>(pl.size());
  const int tn = threads;
  pair_cut.assign(tn + 1, np);
  pair_cut[0] = 0;
  foreign.assign(tn, {});
  ordered = true;
  if (tn == 1) return;  // one thread: every pair its own
  int t = 1;
  std::int32_t last_g = 0;
  for (long q = 0; q < np; ++q) {
    const std::int32_t g = pl.generator(q);
    if (g < last_g) {
      // Not in generator order (a restored list the engine did not build):
      // thread 0 evaluates every pair (Engine::forces_body).
      ordered = false;
      pair_cut.assign(tn + 1, np);
      pair_cut[0] = 0;
      foreign.assign(tn, {});
      return;
    }
    last_g = g;
    while (t < tn && g >= cut[t]) pair_cut[t++] = q;
    // g's owner is t - 1: the last range whose start is at most g.
    const std::int32_t other = g == pl.a[q] ? pl.b[q] : pl.a[q];
    const long to = owner(other);
    if (to != t - 1) foreign[to].q.push_back(static_cast<std::int32_t>(q));
  }
  for (int k = 0; k < tn; ++k) {
    Foreign& f = foreign[k];
    const std::size_t m = f.size();
    f.below = std::lower_bound(f.q.begin(), f.q.end(), pair_cut[k]) - f.q.begin();
    f.a.resize(m);
    f.b.resize(m);
    f.image.resize(m);
    for (std::size_t e = 0; e < m; ++e) {
      f.a[e] = pl.a[f.q[e]];
      f.b[e] = pl.b[f.q[e]];
      f.image[e] = pl.image[f.q[e]];
    }
    f.force.assign(m, Vec3{});
    f.nxf.assign(m, Vec3{});
    f.overlap.assign(m, -1.0);
    f.particle.assign(f.a.begin(), f.a.end());
    f.particle.insert(f.particle.end(), f.b.begin(), f.b.end());
    std::sort(f.particle.begin(), f.particle.end());
    f.particle.erase(std::unique(f.particle.begin(), f.particle.end()), f.particle.end());
    auto entry = [&](std::int32_t i) {
      return static_cast<std::int32_t>(std::lower_bound(f.particle.begin(), f.particle.end(), i) - f.particle.begin());
    };
    f.va.resize(m);
    f.vb.resize(m);
    for (std::size_t e = 0; e < m; ++e) {
      f.va[e] = entry(f.a[e]);
      f.vb[e] = entry(f.b[e]);
    }
    const std::size_t nv = f.particle.size();
    f.vx.resize(nv);
    f.vv.resize(nv);
    f.vw.resize(nv);
    f.vradius.resize(nv);
    f.vspecies.resize(nv);
    snapshot(pl, k);
  }
  // Exports: each thread's particles in other threads' views.
  for (int k = 0; k < tn; ++k) foreign[k].exported.clear();
  for (int k = 0; k < tn; ++k)
    for (std::int32_t i : foreign[k].particle) {
      const int o = static_cast<int>(owner(i));
      if (o != k) foreign[o].exported.push_back(i);
    }
  for (int k = 0; k < tn; ++k) {
    Foreign& f = foreign[k];
    std::sort(f.exported.begin(), f.exported.end());
    f.exported.erase(std::unique(f.exported.begin(), f.exported.end()), f.exported.end());
    f.ex.resize(f.exported.size());
    f.ev.resize(f.exported.size());
    f.ew.resize(f.exported.size());
  }
  for (int k = 0; k < tn; ++k) {
    Foreign& f = foreign[k];
    f.src_thread.resize(f.particle.size());
    f.src_slot.resize(f.particle.size());
    for (std::size_t e = 0; e < f.particle.size(); ++e) {
      const std::int32_t i = f.particle[e];
      const int o = static_cast<int>(owner(i));
      f.src_thread[e] = o;
      const auto& ex = foreign[o].exported;
      f.src_slot[e] = o == k ? -1 : static_cast<std::int32_t>(std::lower_bound(ex.begin(), ex.end(), i) - ex.begin());
    }
  }
}

void ThreadOwnership::snapshot(const PairList& pl, int tid) {
  Foreign& f = foreign[tid];
  f.history.resize(f.size());
  for (std::size_t e = 0; e < f.size(); ++e) f.history[e] = pl.history[f.q[e]];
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
  samples_.insert(samples_.end(), busy_pairs.begin(), busy_pairs.end());
  samples_.insert(samples_.end(), busy_particles.begin(), busy_particles.end());
  const std::size_t steps = samples_.size() / (2 * tn);
  if (steps < kBalanceSteps) return false;
  std::vector<double> median(2 * tn), one(steps);
  for (int t = 0; t < 2 * tn; ++t) {
    for (std::size_t s = 0; s < steps; ++s) one[s] = samples_[s * 2 * tn + t];
    std::nth_element(one.begin(), one.begin() + steps / 2, one.end());
    median[t] = one[steps / 2];
  }
  samples_.clear();
  particle_cut = even_cuts(particle_cut, std::vector<double>(median.begin() + tn, median.end()), n);
  std::vector<long> next = even_cuts(cut, std::vector<double>(median.begin(), median.begin() + tn), n);
  if (next == cut) return false;
  cut.swap(next);
  assign_pairs(pl);
  return true;
}

std::size_t ThreadOwnership::bytes() const {
  std::size_t b = 0;
  for (const auto& f : foreign)
    b += (f.q.capacity() + f.a.capacity() + f.b.capacity() + f.particle.capacity() + f.va.capacity() +
          f.vb.capacity() + f.vspecies.capacity()) * sizeof(std::int32_t) + f.image.capacity() +
         (f.history.capacity() + f.force.capacity() + f.nxf.capacity() + f.vx.capacity() + f.vv.capacity() +
          f.vw.capacity()) * sizeof(Vec3) +
         (f.overlap.capacity() + f.vradius.capacity()) * sizeof(double);
  return b + samples_.capacity() * sizeof(double);
}

}  // namespace shz
