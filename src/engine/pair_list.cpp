#include "engine/pair_list.hpp"

#include <cstdint>

namespace shz {

void PairList::build_gather(std::size_t n, std::vector<std::int32_t>& fill) {
  offset.assign(n + 1, 0);
  for (std::size_t p = 0; p < a.size(); ++p) { ++offset[a[p] + 1]; ++offset[b[p] + 1]; }
  for (std::size_t i = 0; i < n; ++i) offset[i + 1] += offset[i];
  entry.resize(2 * a.size());
  fill.assign(offset.begin(), offset.end() - 1);
  for (std::size_t p = 0; p < a.size(); ++p) {
    entry[fill[a[p]]++] = static_cast<std::int32_t>(4 * p);
    entry[fill[b[p]]++] = static_cast<std::int32_t>(4 * p + (image[p] != 0 ? 3 : 1));
  }
  first.resize(n);
  last.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const bool any = offset[i + 1] > offset[i];
    first[i] = any ? entry[offset[i]] >> 2 : INT32_MAX;
    last[i] = any ? entry[offset[i + 1] - 1] >> 2 : -1;
  }
}

}  // namespace shz
