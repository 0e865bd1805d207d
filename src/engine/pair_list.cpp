#include "engine/pair_list.hpp"

namespace shz {

void PairList::build_gather(std::size_t n) {
  offset.assign(n + 1, 0);
  for (std::size_t p = 0; p < a.size(); ++p) { ++offset[a[p] + 1]; ++offset[b[p] + 1]; }
  for (std::size_t i = 0; i < n; ++i) offset[i + 1] += offset[i];
  entry.resize(2 * a.size());
  std::vector<std::int32_t> fill(offset.begin(), offset.end() - 1);
  for (std::size_t p = 0; p < a.size(); ++p) {
    entry[fill[a[p]]++] = static_cast<std::int32_t>(2 * p);
    entry[fill[b[p]]++] = static_cast<std::int32_t>(2 * p + 1);
  }
}

}  // namespace shz
