#include "engine/history_carry.hpp"

namespace shz {

namespace {
std::uint64_t pair_key(std::int64_t ia, std::int64_t ib) {
  return (static_cast<std::uint64_t>(ia) << 32) | static_cast<std::uint64_t>(ib);
}
}  // namespace

void KeptHistories::keep(const PairList& old, const std::vector<std::int8_t>& wrap, const Wedge& wedge) {
  const std::size_t n = wrap.size();
  a_.clear();
  b_.clear();
  h_.clear();
  // At most every pair: reserved, so that the arrays do not grow by copies.
  a_.reserve(old.size());
  b_.reserve(old.size());
  h_.reserve(old.size());
  start_.assign(n + 1, 0);
  by_generator_ = true;
  std::int32_t last_gen = 0;
  for (std::size_t q = 0; q < old.size(); ++q) {
    const std::int32_t gen = old.generator(q);
    by_generator_ = by_generator_ && gen >= last_gen;
    last_gen = gen;
    if (old.history[q] == Vec3{}) continue;
    const int a = old.a[q];
    const RotZ r = wedge.rotation(wrap[a]);
    a_.push_back(a);
    b_.push_back(old.b[q]);
    h_.push_back(r(old.history[q]));
    ++start_[gen + 1];
  }
  if (by_generator_)
    for (std::size_t i = 0; i < n; ++i) start_[i + 1] += start_[i];
}

void KeptHistories::renumber(const std::vector<std::int32_t>& order) {
  std::vector<std::int32_t> new_index(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) new_index[order[k]] = static_cast<std::int32_t>(k);
  for (auto& a : a_) a = new_index[a];
  for (auto& b : b_) b = new_index[b];
}

// Counting sort by a, stable (pair order within a).
void KeptHistories::bucket_by_a(std::size_t n) {
  const std::size_t m = a_.size();
  start_.assign(n + 1, 0);
  for (std::int32_t a : a_) ++start_[a + 1];
  for (std::size_t i = 0; i < n; ++i) start_[i + 1] += start_[i];
  std::vector<std::int32_t> fill(start_.begin(), start_.end() - 1);
  std::vector<std::int32_t> bs(m);
  std::vector<Vec3> hs(m);
  for (std::size_t e = 0; e < m; ++e) {
    const std::int32_t slot = fill[a_[e]]++;
    bs[slot] = b_[e];
    hs[slot] = h_[e];
  }
  b_.swap(bs);
  h_.swap(hs);
}

void KeptHistories::carry_to(PairList& list, const std::vector<std::int32_t>* order,
                             const std::vector<std::int8_t>& wrap) {
  list.history.assign(list.a.size(), Vec3{});
  if (b_.empty()) return;
  const std::size_t m = list.a.size();
  if (!by_generator_) {
    bucket_by_a(wrap.size());
    const std::int32_t* os = start_.data();
    const std::int32_t* ob = b_.data();
#pragma omp parallel for schedule(static)
    for (std::size_t q = 0; q < m; ++q) {
      const std::int32_t a = list.a[q], b = list.b[q];
      for (std::int32_t e = os[a]; e < os[a + 1]; ++e) {
        if (ob[e] == b) {
          list.history[q] = h_[e];
          break;
        }
      }
    }
    return;
  }
  const std::int32_t* os = start_.data();
  const std::int32_t* oa = a_.data();
  const std::int32_t* ob = b_.data();
  const std::int32_t* old_of = order ? order->data() : nullptr;  // old index of new index k
  const std::int8_t* wrapped = wrap.data();                      // by old index
  // (a, b) as one key, for one comparison per kept spring.
  std::vector<std::uint64_t> keys(a_.size());
  std::uint64_t* okey = keys.data();
  const long n_kept = static_cast<long>(a_.size());
#pragma omp parallel for schedule(static)
  for (long e = 0; e < n_kept; ++e) okey[e] = pair_key(oa[e], ob[e]);
  // The kept spring of the pair `key` among those old particle og listed,
  // or null. Without a branch per entry: the groups are short (~2-4) and an
  // early exit mispredicted.
  auto find = [&](std::int32_t og, std::uint64_t key) -> const Vec3* {
    std::int32_t hit = -1;
    for (std::int32_t e = os[og]; e < os[og + 1]; ++e) hit = okey[e] == key ? e : hit;
    return hit < 0 ? nullptr : &h_[static_cast<std::size_t>(hit)];
  };
#pragma omp parallel for schedule(static)
  for (std::size_t q = 0; q < m; ++q) {
    const std::int32_t a = list.a[q], b = list.b[q];
    // The old list's generator of this pair: the same rule on the old
    // indices (the smaller new index need not be the smaller old one).
    const std::int32_t a0 = old_of ? old_of[a] : a, b0 = old_of ? old_of[b] : b;
    const std::int32_t g0 = PairList::generator_of(a0, b0, list.image[q]);
    const std::uint64_t key = pair_key(a, b);
    const Vec3* h = find(g0, key);
    if (h == nullptr && (wrapped[a0] != 0 || wrapped[b0] != 0)) h = find(g0 == a0 ? b0 : a0, key);
    if (h != nullptr) list.history[q] = *h;
  }
}

}  // namespace shz
