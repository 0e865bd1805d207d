// Which thread evaluates which pairs (engine/thread_ownership.hpp): every pair
// once by the thread owning the particle that listed it, and once more by the
// thread owning its other particle when that is another thread; a list out of
// generator order falls back to one thread's pair loop with the same bits.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <random>

#include "engine/engine.hpp"
#include "engine/thread_ownership.hpp"
#include "engine_fixtures.hpp"

namespace shz {
namespace {

// A list as the engine builds it: for every particle g in index order, its
// pairs with higher indices (image 0), then some through a wedge image
// (a = g, b anywhere, image +-1).
PairList random_list(long n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> count(0, 5), offset(1, 40), image(0, 9);
  std::uniform_int_distribution<long> anywhere(0, n - 1);
  PairList pl;
  for (long g = 0; g < n; ++g) {
    const int k = count(rng);
    for (int e = 0; e < k; ++e) {
      const long o = g + offset(rng);
      if (o >= n) continue;
      // a is the smaller id, which need not be the smaller index
      const bool swap = (e & 1) != 0;
      pl.a.push_back(static_cast<std::int32_t>(swap ? o : g));
      pl.b.push_back(static_cast<std::int32_t>(swap ? g : o));
      pl.image.push_back(0);
    }
    if (image(rng) == 0) {
      long o = anywhere(rng);
      if (o == g) o = (g + 1) % n;
      pl.a.push_back(static_cast<std::int32_t>(g));
      pl.b.push_back(static_cast<std::int32_t>(o));
      pl.image.push_back(static_cast<std::int8_t>(o % 2 == 0 ? 1 : -1));
    }
  }
  pl.history.resize(pl.a.size());
  for (std::size_t q = 0; q < pl.a.size(); ++q) pl.history[q] = {1.0 * q, -2.0 * q, 0.5};
  pl.resize_results();
  for (std::size_t q = 0; q < pl.a.size(); ++q) pl.overlap[q] = 0.25 * static_cast<double>(q) - 3.0;
  return pl;
}

TEST(ThreadOwnership, EveryPairIsOwnedByItsGeneratorAndForeignWhereItCrosses) {
  const long n = 3000;
  const PairList pl = random_list(n, 5);
  long crossing_images = 0;
  for (int tn : {2, 3, 5}) {
    ThreadOwnership own;
    own.build(pl, n, tn);
    ASSERT_TRUE(own.valid(tn));
    ASSERT_TRUE(own.ordered);
    ASSERT_EQ(own.cut.size(), static_cast<std::size_t>(tn + 1));
    EXPECT_EQ(own.cut.front(), 0);
    EXPECT_EQ(own.cut.back(), n);
    EXPECT_TRUE(std::is_sorted(own.cut.begin(), own.cut.end()));
    // The cost model splits evenly: no thread gets less than a fifth of its share.
    for (int t = 0; t < tn; ++t) EXPECT_GT(own.cut[t + 1] - own.cut[t], n / tn / 5) << tn << " threads, " << t;
    EXPECT_EQ(own.pair_cut.front(), 0);
    EXPECT_EQ(own.pair_cut.back(), static_cast<long>(pl.size()));
    std::vector<int> seen_foreign(pl.size(), 0);
    for (int t = 0; t < tn; ++t) {
      // Own pairs: exactly those whose generator this thread owns.
      for (long q = own.pair_cut[t]; q < own.pair_cut[t + 1]; ++q) EXPECT_EQ(own.owner(pl.generator(q)), t) << q;
      const ThreadOwnership::Work& f = own.work[t];
      EXPECT_TRUE(std::is_sorted(f.q.begin(), f.q.end()));
      EXPECT_EQ(f.below, std::lower_bound(f.q.begin(), f.q.end(), own.pair_cut[t]) - f.q.begin());
      for (std::size_t e = 0; e < f.size(); ++e) {
        const std::int32_t q = f.q[e];
        ++seen_foreign[q];
        EXPECT_EQ(own.particle_of(t, f.a[e]), pl.a[q]);
        EXPECT_EQ(own.particle_of(t, f.b[e]), pl.b[q]);
        EXPECT_EQ(f.image[e], pl.image[q]);
        crossing_images += pl.image[q] != 0;
      }
    }
    // Foreign exactly where the two particles have different owners, to the
    // owner of the one that did not list it.
    long crossing = 0;
    for (std::size_t q = 0; q < pl.size(); ++q) {
      const std::int32_t g = pl.generator(q), o = g == pl.a[q] ? pl.b[q] : pl.a[q];
      const bool crosses = own.owner(g) != own.owner(o);
      crossing += crosses;
      ASSERT_EQ(seen_foreign[q], crosses ? 1 : 0) << q;
      if (crosses) {
        const auto& fq = own.work[own.owner(o)].q;
        EXPECT_TRUE(std::binary_search(fq.begin(), fq.end(), static_cast<std::int32_t>(q))) << q;
      }
    }
    EXPECT_GT(crossing, 10) << tn;  // else the test would test little
  }
  EXPECT_GT(crossing_images, 10);
}

// What each thread reads (Engine::pair_loop): its own particles at their
// indices and exactly the other threads' particles that its pairs take part
// in at its imports, each copied from its owner's export buffer; every
// thread exports exactly its particles that others import; prepare() gives
// the own pairs' renumbered a, b, and the build the foreign pairs' own copies
// of their histories and overlaps.
TEST(ThreadOwnership, ImportsAndExportsNameTheRightParticles) {
  const long n = 3000;
  const PairList pl = random_list(n, 11);
  for (int tn : {2, 3, 5}) {
    ThreadOwnership own;
    own.build(pl, n, tn);
    ASSERT_TRUE(own.ordered);
    std::vector<std::vector<std::int32_t>> wanted(tn);  // per owner: what others import
    long imports = 0;
    for (int t = 0; t < tn; ++t) {
      own.prepare(pl, t);
      const ThreadOwnership::Work& f = own.work[t];
      const Halo::Member& hm = own.halo.member(t);
      // Its imports: the other threads' particles of its own and foreign pairs.
      std::vector<std::int32_t> needed;
      auto note = [&](std::int32_t i) {
        if (own.owner(i) != t) needed.push_back(i);
      };
      for (long q = own.pair_cut[t]; q < own.pair_cut[t + 1]; ++q) {
        note(pl.a[q]);
        note(pl.b[q]);
      }
      for (std::int32_t q : f.q) {
        note(pl.a[q]);
        note(pl.b[q]);
      }
      std::sort(needed.begin(), needed.end());
      needed.erase(std::unique(needed.begin(), needed.end()), needed.end());
      EXPECT_EQ(hm.imported, needed) << tn << " threads, thread " << t;
      EXPECT_EQ(hm.base, imports);
      imports += static_cast<long>(hm.imported.size());
      // Every index the kernel reads is its own particle or one of its imports.
      auto local_ok = [&](std::int32_t j) {
        return (j >= own.cut[t] && j < own.cut[t + 1]) ||
               (j >= n + hm.base && j < n + hm.base + static_cast<long>(hm.imported.size()));
      };
      const long q0 = own.pair_cut[t];
      ASSERT_EQ(f.own_a.size(), static_cast<std::size_t>(own.pair_cut[t + 1] - q0));
      ASSERT_EQ(f.own_b.size(), f.own_a.size());
      for (long q = q0; q < own.pair_cut[t + 1]; ++q) {
        ASSERT_TRUE(local_ok(f.own_a[q - q0]) && local_ok(f.own_b[q - q0])) << q;
        EXPECT_EQ(own.particle_of(t, f.own_a[q - q0]), pl.a[q]);
        EXPECT_EQ(own.particle_of(t, f.own_b[q - q0]), pl.b[q]);
      }
      for (std::size_t e = 0; e < f.size(); ++e) {
        ASSERT_TRUE(local_ok(f.a[e]) && local_ok(f.b[e])) << e;
        EXPECT_EQ(f.history[e], pl.history[f.q[e]]);
        EXPECT_EQ(f.overlap[e], pl.overlap[f.q[e]]);
      }
      ASSERT_EQ(hm.import_from.size(), hm.imported.size());
      ASSERT_EQ(hm.import_slot.size(), hm.imported.size());
      for (std::size_t e = 0; e < hm.imported.size(); ++e) {
        const std::int32_t i = hm.imported[e];
        ASSERT_EQ(hm.import_from[e], own.owner(i));
        ASSERT_NE(hm.import_from[e], t);
        const Halo::Member& src = own.halo.member(hm.import_from[e]);
        ASSERT_GE(hm.import_slot[e], 0);
        ASSERT_LT(hm.import_slot[e], static_cast<std::int32_t>(src.exported.size()));
        EXPECT_EQ(src.exported[hm.import_slot[e]], i);
        wanted[hm.import_from[e]].push_back(i);
      }
    }
    EXPECT_EQ(own.halo.size(), imports);
    EXPECT_GT(imports, 0) << tn;  // the random list crosses the cuts
    for (int t = 0; t < tn; ++t) {
      std::sort(wanted[t].begin(), wanted[t].end());
      wanted[t].erase(std::unique(wanted[t].begin(), wanted[t].end()), wanted[t].end());
      EXPECT_EQ(own.halo.member(t).exported, wanted[t]) << tn << " threads, thread " << t;
      for (int buffer = 0; buffer < 2; ++buffer) EXPECT_EQ(own.halo.member(t).ex[buffer].size(), wanted[t].size());
    }
  }
}

TEST(ThreadOwnership, ListOutOfGeneratorOrderHasNoForeignPairs) {
  const long n = 500;
  PairList pl = random_list(n, 9);
  std::reverse(pl.a.begin(), pl.a.end());
  std::reverse(pl.b.begin(), pl.b.end());
  std::reverse(pl.image.begin(), pl.image.end());
  ThreadOwnership own;
  own.build(pl, n, 2);
  EXPECT_FALSE(own.ordered);
  EXPECT_EQ(own.work[0].size() + own.work[1].size(), 0u);
  EXPECT_EQ(own.halo.size(), 0);
}

// A restored list out of generator order (the engine never builds one) is
// evaluated by thread 0 alone: on 2 and 3 threads the same bits as on one.
TEST(ThreadOwnership, RestoredListOutOfOrderGivesTheOneThreadBits) {
  const test::ShearedGas g(400, 11);
  const int saved_threads = omp_get_max_threads();
  omp_set_num_threads(1);
  Engine e = g.engine();
  e.run(6000);
  // Just after a rebuild, so that the next steps keep the restored list.
  for (const long r = e.rebuilds(); e.rebuilds() == r;) e.step();
  const DataBundle reversed = test::with_pairs_reversed(e.save());
  // Few enough steps that the restored list is used throughout.
  const long steps = 10;
  Engine one = g.engine();
  one.restore(reversed);
  const long rebuilds = one.rebuilds();
  one.run(steps);
  ASSERT_EQ(one.rebuilds(), rebuilds) << "the restored list was replaced: the test would test little";
  for (int threads : {2, 3}) {
    omp_set_num_threads(threads);
    Engine many = g.engine();
    many.restore(reversed);
    many.run(steps);
    EXPECT_EQ(many.digest(), one.digest()) << threads << " threads";
  }
  omp_set_num_threads(saved_threads);
}

// Driven from inside another parallel region, the engine's own regions are
// nested and get teams of one thread (at OpenMP's default of one active
// level) while omp_get_max_threads() still says 2: the ownership built for
// 2 threads is not the team that runs. Then thread 0 evaluates every pair
// and the ownership is dropped after the evaluation (Engine::team_): the
// bits of a plain 1-thread run, rebuilds included.
TEST(ThreadOwnership, RunInsideAParallelRegionGivesTheOneThreadBits) {
  const test::ShearedGas g(300, 17, 0.015, 0.0);
  const int saved_threads = omp_get_max_threads();
  const int saved_levels = omp_get_max_active_levels();
  omp_set_num_threads(1);
  Engine one = g.engine();
  one.run(800);
  ASSERT_GT(one.rebuilds(), 2);
  omp_set_num_threads(2);
  omp_set_max_active_levels(1);
  Engine nested = g.engine();
  int max_threads = 0, team = 0;
#pragma omp parallel num_threads(2)
  {
#pragma omp single
    {
      max_threads = omp_get_max_threads();
#pragma omp parallel
      {
#pragma omp single
        team = omp_get_num_threads();
      }
      nested.run(800);
    }
  }
  omp_set_max_active_levels(saved_levels);
  omp_set_num_threads(saved_threads);
  ASSERT_EQ(max_threads, 2) << "the engine would build for the team that runs: the test would test little";
  ASSERT_EQ(team, 1);
  EXPECT_EQ(nested.rebuilds(), one.rebuilds());
  EXPECT_EQ(nested.digest(), one.digest());
}

}  // namespace
}  // namespace shz
