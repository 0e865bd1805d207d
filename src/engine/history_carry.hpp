#pragma once
// Contact histories across a rebuild of the Verlet list: the tangential
// spring of every touching pair moves to the new list's pair of the same two
// particles. A pair's a is the particle with the smaller id in both lists,
// so (a, b) names the pair whatever the wedge images.
//
// Both lists are in the order of the particle whose search listed the pair
// (PairList::generator), so the kept springs stay grouped by it and a new
// pair looks only in its own generator's group, and in its partner's when
// one of the two wrapped through a wedge face (only a wrap changes which
// particle lists a pair across a face): O(pairs), no sort. A list out of
// that order (none the engine builds) is bucketed by a instead.
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"
#include "engine/pair_list.hpp"
#include "geometry/wedge.hpp"

namespace shz {

class KeptHistories {
 public:
  // The springs of the touching pairs of `old`, the list about to be
  // replaced, turned with their a's wrap[a] (engine/pair_search.hpp's
  // wrap_into_wedge, one entry per particle).
  void keep(const PairList& old, const std::vector<std::int8_t>& wrap, const Wedge& wedge);
  // The particles were re-sorted: new index k is old index order[k].
  void renumber(const std::vector<std::int32_t>& order);
  // list.history for the new list (a, b, image filled): the kept spring of
  // each pair, or zero. `order` as in renumber (null: no re-sort since
  // keep), `wrap` as in keep.
  void carry_to(PairList& list, const std::vector<std::int32_t>* order, const std::vector<std::int8_t>& wrap);
  std::size_t size() const { return a_.size(); }
  bool by_generator() const { return by_generator_; }

 private:
  void bucket_by_a(std::size_t n);
  // By generator: in the old list's order, and start_[g] .. start_[g + 1]
  // are those particle g (its index at keep()) listed. Bucketed: b_, h_ of
  // a's pairs at start_[a] .. start_[a + 1].
  std::vector<std::int32_t> a_, b_, start_;
  std::vector<Vec3> h_;
  bool by_generator_ = true;
};

}  // namespace shz
