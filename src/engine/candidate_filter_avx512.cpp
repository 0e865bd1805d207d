// The candidate test of the neighbour search, 8 items at a time
// (engine/candidate_filter.hpp). CMake compiles this file alone with the
// AVX-512F instruction set (and, like every file, -ffp-contract=off: the
// distance is rounded as in the scalar test); the engine calls it only
// where the CPU supports it.
#include <stdexcept>

#include "engine/candidate_filter.hpp"

#if defined(__AVX512F__)
// GCC 12 warns inside its own sign- and zero-extension intrinsics (their
// pass-through operand is deliberately undefined): not our code.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>

namespace shz {

int filter_candidates_w8(const BinnedView& b, const CandidateQuery& q, const int* runs, int n_runs,
                         std::int32_t* sel) {
  const __m512d xi = _mm512_set1_pd(q.x), yi = _mm512_set1_pd(q.y), zi = _mm512_set1_pd(q.z);
  const __m512d ri = _mm512_set1_pd(q.radius), skin = _mm512_set1_pd(q.skin);
  const __m512i iv = _mm512_set1_epi64(q.i), idv = _mm512_set1_epi64(q.id), zero = _mm512_setzero_si512();
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  int m = 0;
  for (int k = 0; k < n_runs; ++k) {
    const int t1 = runs[2 * k + 1];
    for (int t = runs[2 * k]; t < t1; t += 8) {
      // Lanes past t1 read the next run or the padding (BinnedItems::kPad);
      // they are masked off.
      const __mmask8 live = t1 - t >= 8 ? static_cast<__mmask8>(0xFF) : static_cast<__mmask8>((1u << (t1 - t)) - 1);
      const __m512d dx = _mm512_sub_pd(_mm512_loadu_pd(b.x + t), xi);
      const __m512d dy = _mm512_sub_pd(_mm512_loadu_pd(b.y + t), yi);
      const __m512d dz = _mm512_sub_pd(_mm512_loadu_pd(b.z + t), zi);
      // (dx dx + dy dy) + dz dz and (R_i + R_j) + skin, as the scalar test.
      const __m512d d2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
      const __m512d rc = _mm512_add_pd(_mm512_add_pd(ri, _mm512_loadu_pd(b.radius + t)), skin);
      const __mmask8 near = _mm512_cmp_pd_mask(d2, _mm512_mul_pd(rc, rc), _CMP_NGT_UQ);  // !(d2 > rc^2)
      const __m512i j = _mm512_cvtepi32_epi64(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(b.j + t)));
      const __m512i img = _mm512_cvtepi8_epi64(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(b.image + t)));
      const __m512i fr = _mm512_cvtepu8_epi64(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(b.free + t)));
      const __m512i id = _mm512_loadu_si512(b.id + t);
      const __mmask8 direct = _mm512_cmpeq_epi64_mask(img, zero);
      const __mmask8 ordered = static_cast<__mmask8>(
          (direct & _mm512_cmpgt_epi64_mask(j, iv)) |
          (static_cast<__mmask8>(~direct) & _mm512_cmpneq_epi64_mask(j, iv) & _mm512_cmple_epi64_mask(idv, id)));
      const __mmask8 movable = q.free ? static_cast<__mmask8>(0xFF) : _mm512_cmpneq_epi64_mask(fr, zero);
      const __mmask8 pass = static_cast<__mmask8>(near & ordered & movable & live);
      const __m256i ts = _mm256_add_epi32(lane, _mm256_set1_epi32(t));
      _mm512_mask_compressstoreu_epi32(sel + m, static_cast<__mmask16>(pass), _mm512_castsi256_si512(ts));
      m += __builtin_popcount(static_cast<unsigned>(pass));
    }
  }
  return m;
}

bool filter_candidates_w8_built() { return true; }

}  // namespace shz
#pragma GCC diagnostic pop
#else
namespace shz {
int filter_candidates_w8(const BinnedView&, const CandidateQuery&, const int*, int, std::int32_t*) {
  throw std::logic_error("candidate filter avx512: not built");
}
bool filter_candidates_w8_built() { return false; }
}  // namespace shz
#endif
