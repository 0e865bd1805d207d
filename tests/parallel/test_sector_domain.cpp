// The ranks' building blocks without messages: the ghost rule's
// correctness against the one-process pair list (the heart of the MPI runs'
// bit-identity, docs/mpi.md) on equal sectors, balanced sectors and bands
// of sectors (parallel/rank_regions.hpp; its own rules: test_rank_regions.cpp),
// and scatter's subset.
#include <gtest/gtest.h>

#include <algorithm>
#include <tuple>

#include "../engine/engine_fixtures.hpp"
#include "engine/candidate_filter.hpp"
#include "engine/pair_search.hpp"
#include "parallel/sector_domain.hpp"
#include "parallel/rank_regions.hpp"

namespace shz {
namespace {

using parallel::RankRegions;

using test::wedge_of;

// Rank `rank` of `ranks` builds its list as an MPI rank does
// (SectorDomain::redistribute's ghost rule, the pair search on the whole
// cell's grid, the pairs touching an owned particle); the list, in global
// indices, must be the one-process list's pairs touching its owned
// particles, in the one-process order.
void expect_rank_lists_match(const Particles& whole, const Wedge& wedge, const RankRegions& s) {
  const int ranks = s.ranks();
  const double skin = 3e-4;
  double r_max = 0;
  for (double R : whole.radius) r_max = std::max(r_max, R);
  const double cell = 2 * r_max + skin;
  const CandidateFilterFn filter = candidate_filter_function(resolve_pair_kernel(PairKernel::Auto));
  WedgeImages all_images;
  wedge_images(whole.x, wedge, cell, all_images);
  PairList one;
  search_pairs(whole, all_images, cell, skin, filter, one);
  const CellGrid grid = CellGrid::around(whole.x, all_images.x, cell);
  std::size_t covered = 0;
  for (int r = 0; r < ranks; ++r) {
    std::vector<std::int32_t> local;  // global indices, ascending
    std::vector<int> near;
    for (std::size_t i = 0; i < whole.size(); ++i) {
      const int o = s.owner(whole.x[i]);
      s.near(whole.x[i], cell * 1.001 + 1e-12, o, near);
      if (o == r || std::find(near.begin(), near.end(), r) != near.end()) local.push_back(static_cast<std::int32_t>(i));
    }
    Particles p;
    for (std::int32_t i : local) {
      const auto k = static_cast<std::size_t>(i);
      p.add(whole.id[k], whole.species[k], whole.radius[k], 1017, whole.x[k]);
    }
    WedgeImages images;
    wedge_images(p.x, wedge, cell, images);
    PairList mine;
    search_pairs(p, images, cell, skin, filter, mine, &grid);
    using P = std::tuple<std::int32_t, std::int32_t, int>;
    std::vector<P> got, want;
    auto owned = [&](std::int32_t g) { return s.owner(whole.x[static_cast<std::size_t>(g)]) == r; };
    for (std::size_t q = 0; q < mine.size(); ++q) {
      const std::int32_t a = local[static_cast<std::size_t>(mine.a[q])], b = local[static_cast<std::size_t>(mine.b[q])];
      if (owned(a) || owned(b)) got.emplace_back(a, b, mine.image[q]);
    }
    for (std::size_t q = 0; q < one.size(); ++q)
      if (owned(one.a[q]) || owned(one.b[q])) want.emplace_back(one.a[q], one.b[q], one.image[q]);
    EXPECT_EQ(got, want) << "rank " << r << " of " << s.describe();
    EXPECT_LT(local.size(), whole.size()) << "rank " << r << " holds every particle: the ghost rule is vacuous";
    covered += want.size();
  }
  EXPECT_GE(covered, one.size());  // every pair touches an owned particle of some rank
  EXPECT_GT(one.size(), whole.size() / 4);  // a bed with pairs across the cuts, not a gas
}

TEST(SectorDomain, EachRanksPairsAreTheOneProcessPairsOfItsParticlesInOrder) {
  // 700 spheres of 1 mm in a 90-degree wedge, r in [8, 30) mm, 20 mm high
  // (random_bed's exclusion volume ~27 %): pairs across the cuts and the faces.
  const Particles bed = test::random_bed(700, 0.001, 0.008, 0.030, 0.020, kPi / 2, 7);
  for (int ranks : {2, 3, 4}) expect_rank_lists_match(bed, wedge_of(90), RankRegions::sectors(wedge_of(90), ranks));
}

TEST(SectorDomain, BalancedSectorsAndBandsListTheOneProcessPairsInOrder) {
  const Particles bed = test::random_bed(700, 0.001, 0.002, 0.030, 0.020, kPi / 2, 8);
  const Wedge w = wedge_of(90);
  for (int ranks : {2, 3, 4}) expect_rank_lists_match(bed, w, RankRegions::layout(w, ranks, 1, bed.x));
  // Bands of sectors (2 x 2, 2 x 3, 2+3 and rings only).
  for (auto [ranks, bands] : {std::pair{4, 2}, {6, 2}, {5, 2}, {3, 3}})
    expect_rank_lists_match(bed, w, RankRegions::layout(w, ranks, bands, bed.x));
}

TEST(SectorDomain, AFullCellsFirstAndLastSectorsAreNeighbours) {
  const Particles bed = test::random_bed(1200, 0.001, 0.010, 0.030, 0.010, 2 * kPi, 11);
  for (int ranks : {2, 3}) expect_rank_lists_match(bed, Wedge{}, RankRegions::sectors(Wedge{}, ranks));
  expect_rank_lists_match(bed, Wedge{}, RankRegions::layout(Wedge{}, 4, 2, bed.x));
}

TEST(SectorDomain, ScatterKeepsOwnedParticlesAndTheirListPartners) {
  const Particles bed = test::random_bed(600, 0.001, 0.008, 0.030, 0.020, kPi / 2, 3);
  EngineState whole;
  whole.p = bed;
  const Wedge w = wedge_of(90);
  WedgeImages images;
  wedge_images(bed.x, w, 0.0023, images);
  search_pairs(bed, images, 0.0023, 3e-4, candidate_filter_function(PairKernel::Scalar), whole.pairs);
  const parallel::SectorDomain d(w, 1, 3);
  std::vector<std::uint8_t> owned;
  const std::vector<std::int32_t> local = d.local_subset(whole, owned);
  std::size_t n_owned = 0;
  for (std::size_t k = 0; k < local.size(); ++k) {
    const bool o = d.regions().owner(bed.x[static_cast<std::size_t>(local[k])]) == 1;
    EXPECT_EQ(owned[k] != 0, o);
    n_owned += o;
  }
  for (std::size_t q = 0; q < whole.pairs.size(); ++q) {
    const std::int32_t a = whole.pairs.a[q], b = whole.pairs.b[q];
    const bool touches = d.regions().owner(bed.x[static_cast<std::size_t>(a)]) == 1 ||
                         d.regions().owner(bed.x[static_cast<std::size_t>(b)]) == 1;
    if (!touches) continue;
    EXPECT_TRUE(std::binary_search(local.begin(), local.end(), a));
    EXPECT_TRUE(std::binary_search(local.begin(), local.end(), b));
  }
  EXPECT_GT(n_owned, 100u);  // a third of 600, roughly
  EXPECT_LT(local.size(), 500u);
}

}  // namespace
}  // namespace shz
