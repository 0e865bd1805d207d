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
#include "engine/locality_order.hpp"
#include "engine/pair_search.hpp"
#include "parallel/communicator.hpp"
#include "parallel/sector_domain.hpp"

namespace shz {
namespace {

using Triple = std::tuple<std::int64_t, std::int64_t, int>;  // id_a, id_b, image

TEST(RankDomain, RedistributedRanksListTheOneProcessPairsOfTheirParticles) {
  const int rank = parallel::rank(), ranks = parallel::size();
  ASSERT_GE(ranks, 2) << "run under mpirun with 2-4 ranks";
  Wedge wedge;
  wedge.angle = 2 * kPi / 3;  // 120 degrees
  const Particles bed = test::random_bed(900, 0.001, 0.010, 0.030, 0.020, wedge.angle, 5);
  const double skin = 3e-4, cell = 2 * 0.00105 + skin;
  double r_max = 0;
  for (double R : bed.radius) r_max = std::max(r_max, R);
  ASSERT_LE(2 * r_max + skin, cell);
  const CandidateFilterFn filter = candidate_filter_function(PairKernel::Scalar);
  // The whole state as scatter() receives it: a list on the bed as it is.
  EngineState whole;
  whole.p = bed;
  WedgeImages wi;
  wedge_images(bed.x, wedge, cell, wi);
  search_pairs(bed, wi, cell, skin, filter, whole.pairs);
  whole.pairs.history.assign(whole.pairs.size(), Vec3{});
  whole.pairs.force.assign(whole.pairs.size(), Vec3{});
  whole.pairs.nxf.assign(whole.pairs.size(), Vec3{});
  whole.pairs.overlap.assign(whole.pairs.size(), 0.0);
  whole.x_ref = bed.x;
  whole.disk_torque.assign(bed.size(), 0.0);

  parallel::SectorDomain d(wedge);
  EngineState s = whole;
  d.scatter(s, 0);
  ASSERT_EQ(s.p.size(), d.global_index().size());
  for (std::size_t i = 0; i < s.p.size(); ++i)
    EXPECT_EQ(s.p.id[i], bed.id[static_cast<std::size_t>(d.global_index()[i])]);  // the whole's order

  // One process's rebuild with a re-sort (Engine::rebuild_one, no wrap:
  // the bed is inside the wedge).
  Particles one = bed;
  std::vector<std::int32_t> order;
  locality_order(one.x, CellGrid::around(one.x, cell), order);
  one.permute(order);
  WedgeImages oi;
  wedge_images(one.x, wedge, cell, oi);
  PairList ol;
  search_pairs(one, oi, cell, skin, filter, ol);

  // The ranks' rebuild.
  Particles p = s.p;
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
  const parallel::Sectors& sec = d.sectors();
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

}  // namespace
}  // namespace shz

int main(int argc, char** argv) {
  shz::parallel::Session ranks(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  // Every rank runs the test; a failure on any fails the run.
  const int rc = RUN_ALL_TESTS();
  return shz::parallel::any_rank(rc != 0) ? 1 : 0;
}
