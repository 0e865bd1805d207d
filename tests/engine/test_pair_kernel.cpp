// The SIMD pair kernels (engine/pair_kernel.hpp) against the scalar one: a
// dense, two-species, sheared packing in a periodic wedge (so that image
// pairs, sliding and sticking contacts, opening and closing contacts all
// occur) must give bit-identical per-pair results and states for every
// width this CPU supports. The expected values are the scalar kernel's own,
// which the contact-law tests check against theory.
#include <gtest/gtest.h>

#include <omp.h>

#include <cstring>

#include "core/constants.hpp"
#include "engine_fixtures.hpp"

namespace shz {
namespace {

Engine dense_wedge(PairKernel kernel, long prefetch_from = -1) {
  PairTable t(2);
  const Material soft = test::soft_material(0.3), hard{5e6, 0.45, 0.2};
  t.pair(0, 0) = make_pair_params(soft, soft, 4.1e-6);
  t.pair(1, 1) = make_pair_params(hard, hard, 4.1e-6);
  t.pair(0, 1) = t.pair(1, 0) = make_pair_params(soft, hard, 4.1e-6);
  t.wall(0) = make_pair_params(soft, soft, 4.1e-6);
  t.wall(1) = make_pair_params(hard, hard, 4.1e-6);
  // A gas in a 60 degree sector of a cylinder, compressed by gravity onto the
  // floor within the run; species alternate.
  Particles p = test::random_gas(450, 1.2e-3, 0.03, 0.03, 0.3, 7, kPi / 3);
  for (std::size_t i = 0; i < p.size(); ++i) p.species[i] = static_cast<std::int32_t>(i % 2);
  for (auto& w : p.w) w = {50, -30, 20};
  EngineConfig cfg;
  cfg.dt = 2e-6;
  cfg.skin = 2e-4;
  cfg.gravity = {0, 0, -200};
  cfg.kernel = kernel;
  cfg.prefetch_from = prefetch_from;
  Wedge wd;
  wd.angle = kPi / 3;
  WallSet walls = test::cylinder_walls(0.03);
  walls.floors[0].omega_inner = walls.floors[0].omega_outer = 5;  // shear the bottom layer
  return Engine(std::move(p), walls, wd, t, cfg);
}

bool same_bits(const std::vector<Vec3>& u, const std::vector<Vec3>& v) {
  return u.size() == v.size() && std::memcmp(u.data(), v.data(), u.size() * sizeof(Vec3)) == 0;
}

TEST(PairKernel, EveryWidthGivesTheScalarBits) {
  Engine ref = dense_wedge(PairKernel::Scalar);
  ref.run(8000);
  long touching = 0, images = 0;
  for (std::size_t q = 0; q < ref.pairs().size(); ++q) {
    touching += ref.pairs().overlap[q] > 0;
    images += ref.pairs().overlap[q] > 0 && ref.pairs().image[q] != 0;
  }
  // The test means something only if contacts, image contacts and apart pairs exist.
  ASSERT_GT(touching, 150) << "pairs " << ref.pairs().size();
  ASSERT_GT(images, 5) << images;
  ASSERT_LT(touching, static_cast<long>(ref.pairs().size()));
  int tried = 0;
  for (PairKernel k : {PairKernel::SSE2, PairKernel::AVX2, PairKernel::AVX512}) {
    if (!pair_kernel_supported(k)) continue;
    ++tried;
    Engine e = dense_wedge(k);
    EXPECT_EQ(e.pair_kernel(), k);
    e.run(8000);
    EXPECT_EQ(e.digest(), ref.digest()) << pair_kernel_name(k);
    EXPECT_TRUE(same_bits(e.pairs().force, ref.pairs().force)) << pair_kernel_name(k);
    EXPECT_TRUE(same_bits(e.pairs().nxf, ref.pairs().nxf)) << pair_kernel_name(k);
    EXPECT_TRUE(same_bits(e.pairs().history, ref.pairs().history)) << pair_kernel_name(k);
    EXPECT_TRUE(same_bits(e.particles().f, ref.particles().f)) << pair_kernel_name(k);
    EXPECT_TRUE(same_bits(e.particles().t, ref.particles().t)) << pair_kernel_name(k);
  }
  // SSE2 is part of every x86-64 CPU, so at least one vector width ran there.
#if defined(__x86_64__)
  EXPECT_GE(tried, 1);
#endif
}

// Several threads: particles whose pairs lie in one thread's range are
// scattered by it, the others gathered; both must give the one-thread bits,
// for cuts anywhere (3 and 5 threads put them in other places than 2).
TEST(PairKernel, ThreadCountsGiveTheSameBits) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  Engine ref = dense_wedge(PairKernel::Auto);
  ref.run(3000);
  for (int threads : {2, 3, 5}) {
    omp_set_num_threads(threads);
    Engine e = dense_wedge(PairKernel::Auto);
    e.run(3000);
    EXPECT_EQ(e.digest(), ref.digest()) << threads << " threads";
    EXPECT_TRUE(same_bits(e.particles().f, ref.particles().f)) << threads << " threads";
    EXPECT_TRUE(same_bits(e.particles().t, ref.particles().t)) << threads << " threads";
    // The imports' tail of the arrays (Engine's ImportTail) exists only
    // during a force evaluation.
    const std::size_t n = ref.particles().size();
    for (std::size_t m : {e.particles().x.size(), e.particles().v.size(), e.particles().w.size(),
                          e.particles().radius.size(), e.particles().species.size()})
      EXPECT_EQ(m, n) << threads << " threads";
  }
  omp_set_num_threads(saved);
}

// Engine::run(n) skips storing per-pair force and n x f_t on its first n-1
// steps where no gather reads them, and fuses the next step's drift into
// their particle loops. That must change no bit: the same state, and after
// the run the same per-pair results, as n single steps (which store every
// step and drift in a loop of their own), on one thread and on three (where
// the gathered particles' pairs must still be stored on every step).
TEST(PairKernel, RunOfStepsGivesTheBitsOfSingleSteps) {
  const int saved = omp_get_max_threads();
  for (int threads : {1, 3}) {
    omp_set_num_threads(threads);
    Engine lazy = dense_wedge(PairKernel::Auto), stored = dense_wedge(PairKernel::Auto);
    lazy.run(1500);
    for (int k = 0; k < 1500; ++k) stored.step();
    EXPECT_EQ(lazy.digest(), stored.digest()) << threads << " threads";
    EXPECT_TRUE(same_bits(lazy.particles().f, stored.particles().f)) << threads << " threads";
    EXPECT_TRUE(same_bits(lazy.pairs().force, stored.pairs().force)) << threads << " threads";
    EXPECT_TRUE(same_bits(lazy.pairs().nxf, stored.pairs().nxf)) << threads << " threads";
    EXPECT_TRUE(same_bits(lazy.pairs().history, stored.pairs().history)) << threads << " threads";
  }
  omp_set_num_threads(saved);
}

// The pair loop's prefetch (EngineConfig::prefetch_from) changes no bit:
// never, always, and tuned by timing (whose trial turns it on and off every
// PrefetchTuner::kBlock steps) give the same state, on 1 and on 3 threads.
TEST(PairKernel, PrefetchChangesNoBit) {
  const int saved = omp_get_max_threads();
  for (int threads : {1, 3}) {
    omp_set_num_threads(threads);
    Engine never = dense_wedge(PairKernel::Auto, 1L << 40), always = dense_wedge(PairKernel::Auto, 0),
           tuned = dense_wedge(PairKernel::Auto, -1);
    EXPECT_FALSE(never.prefetching());
    EXPECT_TRUE(always.prefetching());
    never.run(3000);
    always.run(3000);
    tuned.run(3000);
    // The trial ran both ways.
    EXPECT_TRUE(tuned.profile().tuner().tuned());
    EXPECT_GT(tuned.profile().tuner().mean_seconds(true), 0.0);
    EXPECT_GT(tuned.profile().tuner().mean_seconds(false), 0.0);
    for (const Engine* e : {&always, &tuned}) {
      EXPECT_EQ(e->digest(), never.digest()) << threads << " threads";
      EXPECT_TRUE(same_bits(e->particles().f, never.particles().f)) << threads << " threads";
      EXPECT_TRUE(same_bits(e->pairs().history, never.pairs().history)) << threads << " threads";
    }
  }
  omp_set_num_threads(saved);
}

TEST(PairKernel, AutoPicksASupportedWidth) {
  const PairKernel k = resolve_pair_kernel(PairKernel::Auto);
  EXPECT_NE(k, PairKernel::Auto);
  EXPECT_TRUE(pair_kernel_supported(k));
  EXPECT_EQ(dense_wedge(PairKernel::Auto).pair_kernel(), k);
}

TEST(PairKernel, NamesParseAndBadNamesAreRejected) {
  for (PairKernel k : {PairKernel::Auto, PairKernel::Scalar, PairKernel::SSE2, PairKernel::AVX2, PairKernel::AVX512})
    EXPECT_EQ(parse_pair_kernel(pair_kernel_name(k)), k);
  try {
    parse_pair_kernel("avx1024");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("avx1024"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("avx512"), std::string::npos) << e.what();
  }
  for (PairKernel k : {PairKernel::AVX2, PairKernel::AVX512}) {
    if (!pair_kernel_supported(k)) {
      EXPECT_THROW(pair_kernel_function(k), std::invalid_argument);
      EXPECT_THROW(parse_supported_pair_kernel(pair_kernel_name(k)), std::invalid_argument);
    } else {
      EXPECT_EQ(parse_supported_pair_kernel(pair_kernel_name(k)), k);
    }
  }
  EXPECT_THROW(parse_supported_pair_kernel("avx1024"), std::invalid_argument);
}

}  // namespace
}  // namespace shz
