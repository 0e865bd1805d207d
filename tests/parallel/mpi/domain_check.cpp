// The ranks' building blocks with real messages (run under mpirun, 2-4
// ranks: ctest parallel.mpi_domain_*): SectorDomain's scatter, a rebuild's
// redistribution with the global re-sort, the pair search on the whole
// cell's grid, and the rank halo's exchange, against one process doing the
// same on the whole bed, which every rank builds identically. The expected
// values are the one-process results computed here, not constants.
#include <gtest/gtest.h>

#include <algorithm>
#include <tuple>

#include "../../engine/engine_fixtures.hpp"
#include "engine/candidate_filter.hpp"
#include "engine/engine.hpp"
#include "engine/locality_order.hpp"
#include "engine/pair_search.hpp"
#include "parallel/communicator.hpp"
#include "parallel/sector_domain.hpp"

namespace shz {
namespace {

using Triple = std::tuple<std::int64_t, std::int64_t, int>;  // id_a, id_b, image

// The whole cell as SectorDomain::scatter receives it between runs: the bed
// and its pair list, with zero springs and results.
EngineState whole_state(const Particles& bed, const Wedge& wedge, double cell, double skin) {
  EngineState whole;
  whole.p = bed;
  WedgeImages wi;
  wedge_images(bed.x, wedge, cell, wi);
  search_pairs(bed, wi, cell, skin, candidate_filter_function(PairKernel::Scalar), whole.pairs);
  whole.pairs.history.assign(whole.pairs.size(), Vec3{});
  whole.pairs.force.assign(whole.pairs.size(), Vec3{});
  whole.pairs.nxf.assign(whole.pairs.size(), Vec3{});
  whole.pairs.overlap.assign(whole.pairs.size(), 0.0);
  whole.x_ref = bed.x;
  whole.disk_torque.assign(bed.size(), 0.0);
  return whole;
}

// A rebuild with a re-sort on every rank (SectorDomain::redistribute, from
// p, the scattered particles at the bed's positions) against one process's
// (Engine::rebuild_one, no wrap: the bed is inside the wedge): each rank's
// pairs touching its owned particles are the one-process list's, in order,
// every particle is owned once, and the halo brings every ghost its owner's
// values.
void expect_rebuild_matches(parallel::SectorDomain& d, Particles p, const Particles& bed, const Wedge& wedge,
                            double cell, double skin) {
  const int rank = parallel::rank(), ranks = parallel::size();
  const CandidateFilterFn filter = candidate_filter_function(PairKernel::Scalar);
  Particles one = bed;  // the bed as the rebuild sees it
  std::vector<std::int32_t> order;
  locality_order(one.x, CellGrid::around(one.x, cell), order);
  one.permute(order);
  WedgeImages oi;
  wedge_images(one.x, wedge, cell, oi);
  PairList ol;
  search_pairs(one, oi, cell, skin, filter, ol);

  // The ranks' rebuild.
  std::vector<KeptSpring> springs;
  d.redistribute(p, springs, true, cell);
  for (std::size_t i = 0; i < p.size(); ++i)
    EXPECT_EQ(p.id[i], one.id[static_cast<std::size_t>(d.global_index()[i])]) << "the global re-sort differs";
  WedgeImages li;
  wedge_images(p.x, wedge, cell, li);
  const CellGrid grid = d.search_grid(p.x, li.x, cell);
  PairList ll;
  search_pairs(p, li, cell, skin, filter, ll, &grid);
  std::vector<Triple> got, want;
  long owned = 0;
  for (std::size_t i = 0; i < p.size(); ++i) owned += d.owned(i);
  for (std::size_t q = 0; q < ll.size(); ++q)
    if (d.owned(static_cast<std::size_t>(ll.a[q])) || d.owned(static_cast<std::size_t>(ll.b[q])))
      got.emplace_back(p.id[static_cast<std::size_t>(ll.a[q])], p.id[static_cast<std::size_t>(ll.b[q])], ll.image[q]);
  const parallel::RankRegions& sec = d.regions();
  for (std::size_t q = 0; q < ol.size(); ++q) {
    const auto a = static_cast<std::size_t>(ol.a[q]), b = static_cast<std::size_t>(ol.b[q]);
    if (sec.owner(one.x[a]) == rank || sec.owner(one.x[b]) == rank) want.emplace_back(one.id[a], one.id[b], ol.image[q]);
  }
  EXPECT_EQ(got, want) << "rank " << rank << " of " << ranks;
  EXPECT_GT(want.size(), 100u);
  EXPECT_EQ(parallel::sum_all(owned), static_cast<long>(bed.size()));  // every particle owned once

  // The halo: each owner writes its particles' x, v, w as functions of the
  // id; after the exchange every ghost holds its owner's values.
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double k = d.owned(i) ? static_cast<double>(p.id[i]) : -1.0;
    p.x[i] = {k, 2 * k, 3 * k};
    p.v[i] = {k + 0.5, 0, 0};
    p.w[i] = {0, 0, k - 0.25};
  }
  d.exchange_ghosts(p);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double k = static_cast<double>(p.id[i]);
    EXPECT_EQ(p.x[i], (Vec3{k, 2 * k, 3 * k})) << "particle id " << p.id[i];
    EXPECT_EQ(p.v[i], (Vec3{k + 0.5, 0, 0}));
    EXPECT_EQ(p.w[i], (Vec3{0, 0, k - 0.25}));
  }
  EXPECT_EQ(d.halo().bytes_sent(), [&]() {
    long long b = 0;
    for (std::size_t k = 0; k < d.halo().peers().size(); ++k) b += 72LL * static_cast<long long>(d.halo().exports(k).size());
    return b;
  }());
}

TEST(RankDomain, RedistributedRanksListTheOneProcessPairsOfTheirParticles) {
  const int ranks = parallel::size();
  ASSERT_GE(ranks, 2) << "run under mpirun with 2-4 ranks";
  Wedge wedge;
  wedge.angle = 2 * kPi / 3;  // 120 degrees
  const Particles bed = test::random_bed(900, 0.001, 0.010, 0.030, 0.020, wedge.angle, 5);
  const double skin = 3e-4, cell = 2 * 0.00105 + skin;
  double r_max = 0;
  for (double R : bed.radius) r_max = std::max(r_max, R);
  ASSERT_LE(2 * r_max + skin, cell);
  // The whole state as scatter() receives it: a list on the bed as it is.
  const EngineState whole = whole_state(bed, wedge, cell, skin);

  parallel::SectorDomain d(wedge);
  EngineState s = whole;
  d.scatter(s, 0);
  ASSERT_EQ(s.p.size(), d.global_index().size());
  for (std::size_t i = 0; i < s.p.size(); ++i)
    EXPECT_EQ(s.p.id[i], bed.id[static_cast<std::size_t>(d.global_index()[i])]);  // the whole's order

  expect_rebuild_matches(d, s.p, bed, wedge, cell, skin);
}

TEST(RankDomain, BandsAndARebalanceKeepTheOneProcessPairs) {
  const int rank = parallel::rank(), ranks = parallel::size();
  Wedge wedge;
  wedge.angle = kPi / 4;  // 45 degrees: 3 and 4 ranks need radial bands
  const Particles bed = test::random_bed(600, 0.001, 0.002, 0.030, 0.030, wedge.angle, 9);
  const double skin = 3e-4, cell = 2 * 0.00105 + skin;
  const EngineState whole = whole_state(bed, wedge, cell, skin);
  parallel::SectorDomain d(wedge);
  d.set_rebalance_at(parallel::kRebalanceAt);
  EngineState s = whole;
  d.scatter(s, 0);
  if (ranks >= 3) {
    EXPECT_GE(d.regions().bands(), 2) << d.regions().describe();
  }
  EXPECT_LE(parallel::RankRegions::imbalance(d.counts()), parallel::kRebalanceAt);
  const parallel::RankRegions before = d.regions();
  // Between the scatter and the rebuild the particles crowd into the first
  // 70 % of the wedge and inwards: the rebuild rebalances, then migrates.
  Particles moved = bed;
  for (Vec3& x : moved.x) {
    const double rho = std::hypot(x.x, x.y) * 0.85, th = before.angle(x) * 0.7;
    x = {rho * std::cos(th), rho * std::sin(th), x.z};
  }
  EXPECT_GT(parallel::RankRegions::imbalance(before.counts(moved.x)), 1.2);
  Particles p = s.p;
  for (std::size_t i = 0; i < p.size(); ++i) p.x[i] = moved.x[static_cast<std::size_t>(d.global_index()[i])];
  expect_rebuild_matches(d, p, moved, wedge, cell, skin);
  EXPECT_EQ(d.rebalances(), 1);
  EXPECT_EQ(d.regions().bands(), before.bands());
  EXPECT_TRUE(d.regions() == before.rebalanced(moved.x)) << "not the regions one process computes from the positions";
  long owned = 0;
  for (std::size_t i = 0; i < d.global_index().size(); ++i) owned += d.owned(i);
  EXPECT_EQ(owned, d.counts()[static_cast<std::size_t>(rank)]);
  EXPECT_LE(parallel::RankRegions::imbalance(d.counts()), 1.02);
}

// Engine::run_distributed keeps every rank on its part between runs;
// collect(Root) builds the whole cell on rank 0 alone, collect(All) on every
// rank. Chunked so, with the collects between, the sheared gas (rebuilds
// every ~100 steps: migrations) ends on the one-process run's digest, and
// its whole state then is the one-process state.
TEST(RankDomain, DistributedRunsCollectTheOneProcessCell) {
  const int ranks = parallel::size();
  const test::ShearedGas gas(400, 11);
  Engine one = gas.engine();
  one.run(400);
  Engine e = gas.engine();
  e.set_rank_domain(std::make_shared<parallel::SectorDomain>(e.wedge()));
  e.run_distributed(200);
  e.collect(Engine::Collect::Root);
  e.collect(Engine::Collect::Root);  // again before a run: no second gather (a rank alone would hang)
  EXPECT_EQ(e.whole_here(), parallel::is_root() || ranks == 1);
  if (parallel::is_root()) {
    EXPECT_EQ(e.particles().size(), gas.p.size());
  }
  if (ranks > 1) {
    EXPECT_THROW(e.particles_mut(), std::logic_error) << "a distributed cell must not be changed";
  }
  e.run_distributed(70);
  e.run_distributed(130);
  EXPECT_GE(e.rebuilds(), 2);
  e.collect(Engine::Collect::Root);
  if (parallel::is_root()) {
    EXPECT_EQ(e.digest(), one.digest());
  }
  e.collect(Engine::Collect::All);
  EXPECT_TRUE(e.whole_here());
  EXPECT_EQ(e.digest(), one.digest()) << "rank " << parallel::rank();
  EXPECT_NO_THROW(e.particles_mut());
  // Whole again: the same state as one process's, array by array.
  EXPECT_EQ(e.particles().id, one.particles().id);
  EXPECT_EQ(e.pairs().a, one.pairs().a);
}

}  // namespace
}  // namespace shz

int main(int argc, char** argv) {
  shz::parallel::Session ranks(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  // Every rank runs the test; a failure on any fails the run.
  const int rc = RUN_ALL_TESTS();
  return shz::parallel::any_rank(rc != 0) ? 1 : 0;
}
