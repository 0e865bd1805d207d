#pragma once
// One cell over MPI ranks by angular sectors (parallel/sectors.hpp): the
// engine's RankDomain (engine/rank_domain.hpp). It keeps, per local
// particle, its global index (its place in the one-process order) and
// whether it is owned; the ghosts' exchange is the rank halo
// (parallel/rank_halo.hpp); migration and the global re-sort run at the
// rebuilds (redistribute), the whole-cell gather and scatter between runs.
#include <cstdint>
#include <vector>

#include "engine/rank_domain.hpp"
#include "geometry/wedge.hpp"
#include "parallel/rank_halo.hpp"
#include "parallel/sectors.hpp"

namespace shz::parallel {

class SectorDomain final : public RankDomain {
 public:
  // For this process's rank among size() ranks (parallel/communicator.hpp).
  explicit SectorDomain(const Wedge& wedge);
  // For tests: rank `rank` of `ranks` (only the functions without messages
  // may be called unless the ranks are real).
  SectorDomain(const Wedge& wedge, int rank, int ranks);

  int ranks() const override { return sectors_.ranks; }
  void scatter(EngineState& s, int n_walls) override;
  void gather(EngineState& s, int n_walls) override;
  void exchange_ghosts(Particles& p) override { halo_.exchange(p); }
  double max_all(double v) override;
  void redistribute(Particles& p, std::vector<KeptSpring>& springs, bool resort, double cell) override;
  CellGrid search_grid(const std::vector<Vec3>& x, const std::vector<Vec3>& images, double cell) override;
  bool owned(std::size_t i) const override { return owned_[i] != 0; }

  const Sectors& sectors() const { return sectors_; }
  const RankHalo& halo() const { return halo_; }
  const std::vector<std::int64_t>& global_index() const { return gidx_; }
  // Bytes this rank sent in the rebuilds' messages (migration, springs,
  // re-sort keys, ghosts, halo requests) and in the whole-cell gathers.
  long long rebuild_bytes() const { return rebuild_bytes_; }
  long long gather_bytes() const { return gather_bytes_; }
  // The local subset scatter() takes of a whole state, without messages:
  // the owned particles, and the partners of their pairs (the list may be
  // a rebuild old: the owned particles' partners, wherever they moved).
  // Returned ascending; owned_out[k]: whether local[k] is owned.
  std::vector<std::int32_t> local_subset(const EngineState& whole, std::vector<std::uint8_t>& owned_out) const;

 private:
  Sectors sectors_;
  int rank_ = 0;
  std::vector<std::int64_t> gidx_;   // per local particle, ascending
  std::vector<std::uint8_t> owned_;  // per local particle
  RankHalo halo_;
  long long rebuild_bytes_ = 0, gather_bytes_ = 0;
};

}  // namespace shz::parallel
