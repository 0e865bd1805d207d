#pragma once
// What the ranks of one cell sent each other, per step and rank: the ghost
// exchange, the rebuilds' messages and the whole-cell gathers
// (docs/mpi.md). A counter snapshot of this rank, and their difference
// summarised over the ranks for the run log and `bench` (collective).
#include <string>

#include "parallel/sector_domain.hpp"

namespace shz::parallel {

struct TrafficCounters {
  long long halo = 0, rebuilds = 0, gathers = 0;  // bytes sent by this rank
  long steps = 0;                                 // ghost exchanges: one per step
  long ghosts = 0;                                // ghosts held now

  static TrafficCounters of(const SectorDomain& d);
  TrafficCounters since(const TrafficCounters& before) const;
};

struct MeanMax {
  double mean = 0, max = 0;
};

// Per step and rank, mean and largest over the ranks; collective.
struct TrafficSummary {
  int ranks = 1;
  MeanMax halo, rebuilds, gathers, ghosts;

  static TrafficSummary over_ranks(const TrafficCounters& mine);
  // "2 ranks, bytes sent per step and rank (mean / largest): ..."
  std::string describe() const;
};

}  // namespace shz::parallel
