#pragma once
// The ranks' halo: which of this rank's owned particles its peers hold as
// ghosts (exports) and which of its particles are ghosts of whose (imports),
// and the per-step exchange of their x, v, w. The threads' halo
// (engine/halo.hpp) copies exports from buffers into the arrays' tail; a
// rank's ghosts are ordinary entries of its particle arrays instead (they
// must sit at their place in the one-process order), so here the exports
// travel as one message per peer and are unpacked in place.
#include <cstdint>
#include <vector>

#include "engine/particles.hpp"

namespace shz::parallel {

class RankHalo {
 public:
  // gidx: the local particles' global indices, ascending; ghosts[k] a local
  // index that is a ghost, owner[k] the rank owning it. Collective: every
  // rank calls it at once (the exporters learn their exports from requests).
  void build(const std::vector<std::int64_t>& gidx, const std::vector<std::int32_t>& ghosts,
             const std::vector<int>& owner, int ranks);
  // The ghosts' x, v, w from their owners; collective.
  void exchange(Particles& p);

  const std::vector<int>& peers() const { return peers_; }
  const std::vector<std::int32_t>& exports(std::size_t k) const { return exports_[k]; }
  const std::vector<std::int32_t>& imports(std::size_t k) const { return imports_[k]; }
  long ghosts() const;
  // Bytes this rank sent in exchanges, and how many exchanges (per step: one).
  long long bytes_sent() const { return bytes_sent_; }
  long exchanges() const { return exchanges_; }
  std::size_t bytes() const;  // heap held: index lists and message buffers

 private:
  std::vector<int> peers_;                          // ascending
  std::vector<std::vector<std::int32_t>> exports_;  // per peer: owned local indices, ascending
  std::vector<std::vector<std::int32_t>> imports_;  // per peer: ghost local indices, ascending
  std::vector<std::vector<char>> send_, recv_;
  long long bytes_sent_ = 0;
  long exchanges_ = 0;
};

}  // namespace shz::parallel
