#pragma once
// Pair parameters per SIMD lane, for the pair and the wall kernels
// (engine/pair_kernel_impl.hpp, engine/wall_kernel_impl.hpp). Included by
// the kernel translation units only, each compiled for its instruction set.
#include <cstdint>

#include "contact/pair_params.hpp"

namespace shz {

template <class T>
struct PairParamsLanes {
  T E_star, G_star, mu, A_n, A_t;
};

// table[idx[l]] per lane from a table of `entries` records, T a Pack<W>
// (core/simd_pack.hpp). Built once per kernel call: one record is a
// broadcast, at most W records (two species: 4 pairs or 2 walls) are read by
// register permutes from the by-field copy made here, larger tables by
// gathers.
template <int W, class T>
class ParamLookup {
 public:
  using Index = typename T::Index;
  ParamLookup(const PairParams* table, int entries) : table_(table), entries_(entries) {
    static_assert(sizeof(PairParams) == 5 * sizeof(double), "PairParams: five doubles, read by field");
    if (entries_ < 1 || entries_ > W) return;
    for (int e = 0; e < entries_; ++e) {
      field_[0][e] = table[e].E_star;
      field_[1][e] = table[e].G_star;
      field_[2][e] = table[e].mu;
      field_[3][e] = table[e].A_n;
      field_[4][e] = table[e].A_t;
    }
  }
  // One record: the caller need not compute indices.
  bool single() const { return entries_ == 1; }
  PairParamsLanes<T> broadcast() const {
    const PairParams& p = table_[0];
    return {T(p.E_star), T(p.G_star), T(p.mu), T(p.A_n), T(p.A_t)};
  }
  PairParamsLanes<T> operator()(const Index& idx) const {
    if (single()) return broadcast();
    if (entries_ <= W)
      return {T::lookup(field_[0], idx), T::lookup(field_[1], idx), T::lookup(field_[2], idx),
              T::lookup(field_[3], idx), T::lookup(field_[4], idx)};
    const double* t = &table_[0].E_star;
    const Index s5 = idx * 5;
    return {T::gather(t, s5), T::gather(t + 1, s5), T::gather(t + 2, s5), T::gather(t + 3, s5), T::gather(t + 4, s5)};
  }

 private:
  const PairParams* table_;
  int entries_;
  alignas(64) double field_[5][W] = {};
};

}  // namespace shz
