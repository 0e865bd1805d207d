#pragma once
// The engine's view of one cell split over MPI ranks (issue #29). The engine
// calls no MPI: src/parallel/ implements this interface (sector_domain.hpp)
// and the driver hands it to Engine::set_rank_domain.
//
// A run scatters the whole cell (one-process order) over the ranks: each
// rank keeps the particles it owns and its ghosts (the particles its owned
// ones can pair with), as a subsequence of the one-process order, and the
// pairs touching an owned particle. gather() puts the whole cell back
// together on every rank, gather_to_root() on rank 0 alone while every rank
// keeps its part (Engine::run_distributed and collect, docs/mpi.md).
// Keeping the one-process order, and binning on the whole cell's grid, makes
// every owned particle's pairs come out in the one-process order, so its
// force sums are the same bits (docs/mpi.md, "Why the same bits").
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"
#include "engine/cell_grid.hpp"
#include "engine/engine_state.hpp"
#include "engine/particles.hpp"

namespace shz {

// A tangential spring travelling with its pair across a rebuild: the pair's
// ids (a the smaller) and the spring in a's frame, already turned with a's wrap.
struct KeptSpring {
  std::int64_t id_a = 0, id_b = 0;
  Vec3 h;
};

class RankDomain {
 public:
  virtual ~RankDomain() = default;
  virtual int ranks() const = 0;
  // The whole state (one-process order) -> this rank's owned particles and
  // ghosts, their pairs touching an owned particle; n_walls: the walls' count.
  virtual void scatter(EngineState& s, int n_walls) = 0;
  // This rank's owned particles and the pairs they list -> the whole state,
  // in the one-process order, on every rank.
  virtual void gather(EngineState& s, int n_walls) = 0;
  // The same whole state built on rank 0 only (into `whole`; elsewhere
  // untouched); every rank keeps `local`, its part, as it was.
  virtual void gather_to_root(const EngineState& local, int n_walls, EngineState& whole) = 0;
  virtual bool is_root() const = 0;
  // Every ghost's x, v, w from its owner (neighbour messages).
  virtual void exchange_ghosts(Particles& p) = 0;
  virtual double max_all(double v) = 0;
  // A rebuild's new distribution, on the wrapped local particles: the
  // regions may move (rebalanced by count), owned particles that left this
  // rank's region move to their new owner, the order is
  // re-sorted over the whole cell when `resort` (engine/locality_order.hpp),
  // the ghosts are chosen afresh within `cell` of the region, and `springs`
  // (this rank's kept springs on entry) gains those of the pairs that its
  // new particles bring. p is replaced by the new owned + ghosts.
  virtual void redistribute(Particles& p, std::vector<KeptSpring>& springs, bool resort, double cell) = 0;
  // The pair search's grid: over the whole cell's particles and images.
  virtual CellGrid search_grid(const std::vector<Vec3>& x, const std::vector<Vec3>& images, double cell) = 0;
  // Whether local particle i is owned here (else a ghost).
  virtual bool owned(std::size_t i) const = 0;
};

}  // namespace shz
