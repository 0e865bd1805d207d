#pragma once
// One cell over MPI ranks by regions balanced by particle count
// (parallel/rank_regions.hpp): the engine's RankDomain
// (engine/rank_domain.hpp). It keeps, per local
// particle, its global index (its place in the one-process order) and
// whether it is owned; the ghosts' exchange is the rank halo
// (parallel/rank_halo.hpp); migration and the global re-sort run at the
// rebuilds (redistribute), the whole-cell gather and scatter between runs.
// The regions are chosen at the first scatter and move only where every
// rank's ownership is set afresh anyway: at a scatter or a rebuild, when the
// counts drift past kRebalanceAt (docs/mpi.md, "What is decomposed").
#include <cstdint>
#include <vector>

#include "engine/rank_domain.hpp"
#include "geometry/wedge.hpp"
#include "parallel/rank_halo.hpp"
#include "parallel/rank_regions.hpp"

namespace shz::parallel {

class SectorDomain final : public RankDomain {
 public:
  // For this process's rank among size() ranks (parallel/communicator.hpp).
  explicit SectorDomain(const Wedge& wedge);
  // For tests: rank `rank` of `ranks` (only the functions without messages
  // may be called unless the ranks are real).
  SectorDomain(const Wedge& wedge, int rank, int ranks);

  int ranks() const override { return regions_.ranks(); }
  void scatter(EngineState& s, int n_walls) override;
  void gather(EngineState& s, int n_walls) override;
  void gather_to_root(const EngineState& local, int n_walls, EngineState& whole) override;
  bool is_root() const override { return rank_ == 0; }
  void exchange_ghosts(Particles& p) override { halo_.exchange(p); }
  double max_all(double v) override;
  void redistribute(Particles& p, std::vector<KeptSpring>& springs, bool resort, double cell) override;
  CellGrid search_grid(const std::vector<Vec3>& x, const std::vector<Vec3>& images, double cell) override;
  bool owned(std::size_t i) const override { return owned_[i] != 0; }

  const RankRegions& regions() const { return regions_; }
  // How often the regions moved (at a scatter or a rebuild); the largest
  // imbalance (max / mean owned count) a check found; the owned counts per
  // rank at the last scatter or rebuild (the same on every rank).
  long rebalances() const { return rebalances_; }
  double worst_imbalance() const { return worst_imbalance_; }
  const std::vector<long>& counts() const { return counts_; }
  // The threshold: kRebalanceAt, or SHZ_REBALANCE_AT from the environment
  // (tests: 1 rebalances whenever the counts differ; docs/mpi.md).
  double rebalance_at() const { return rebalance_at_; }
  void set_rebalance_at(double v) { rebalance_at_ = v; }
  const RankHalo& halo() const { return halo_; }
  const std::vector<std::int64_t>& global_index() const { return gidx_; }
  // Bytes this rank sent in the rebuilds' messages (migration, springs,
  // re-sort keys, ghosts, halo requests) and in the whole-cell gathers.
  long long rebuild_bytes() const { return rebuild_bytes_; }
  long long gather_bytes() const { return gather_bytes_; }
  // Heap held by the domain (global indices, ownership, halo) on this rank.
  std::size_t bytes() const {
    return gidx_.capacity() * sizeof(std::int64_t) + owned_.capacity() + counts_.capacity() * sizeof(long) + halo_.bytes();
  }
  // The local subset scatter() takes of a whole state, without messages:
  // the owned particles, and the partners of their pairs (the list may be
  // a rebuild old: the owned particles' partners, wherever they moved).
  // Returned ascending; owned_out[k]: whether local[k] is owned.
  std::vector<std::int32_t> local_subset(const EngineState& whole, std::vector<std::uint8_t>& owned_out) const;
  // scatter()'s choice of the regions on a whole state, without messages:
  // the first time balanced (or refused), then rebalanced past the threshold.
  void choose_regions(const EngineState& whole);

 private:
  // At a rebuild, before migration: the counts' check and the rebalance.
  void rebalance(const Particles& p);
  // gather's halves: this rank's owned particles and the pairs they list as
  // one message; every rank's messages as the whole state.
  std::vector<char> pack_owned(const EngineState& s, int n_walls) const;
  static EngineState assemble(const std::vector<std::vector<char>>& all, const EngineState& scalars, int n_walls);

  Wedge wedge_;
  RankRegions regions_;
  bool chosen_ = false;  // regions_ chosen on particles (the first scatter)
  double rebalance_at_ = kRebalanceAt;
  long rebalances_ = 0;
  double worst_imbalance_ = 1.0;
  std::vector<long> counts_;
  int rank_ = 0;
  std::vector<std::int64_t> gidx_;   // per local particle, ascending
  std::vector<std::uint8_t> owned_;  // per local particle
  RankHalo halo_;
  long long rebuild_bytes_ = 0, gather_bytes_ = 0;
};

}  // namespace shz::parallel
