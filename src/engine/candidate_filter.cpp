#include "engine/candidate_filter.hpp"

namespace shz {

void BinnedItems::resize(std::size_t n) {
  // Value-initialised: the padding past n is zero (and so is a reused tail).
  const std::size_t m = n + kPad;
  x.assign(m, 0.0);
  y.assign(m, 0.0);
  z.assign(m, 0.0);
  radius.assign(m, 0.0);
  id.assign(m, 0);
  j.assign(m, 0);
  image.assign(m, 0);
  free.assign(m, 0);
}

CandidateFilterFn candidate_filter_function(PairKernel k) {
  // pair_kernel_supported checks the CPU and that the pair kernel's file was
  // built for its instruction set; the filters' files are built alike.
  if (k == PairKernel::AVX512 && filter_candidates_w8_built() && pair_kernel_supported(PairKernel::AVX512))
    return filter_candidates_w8;
  if (k == PairKernel::AVX2 && filter_candidates_w4_built() && pair_kernel_supported(PairKernel::AVX2))
    return filter_candidates_w4;
  return filter_candidates_scalar;
}

}  // namespace shz
