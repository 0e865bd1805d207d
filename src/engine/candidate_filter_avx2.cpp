// The candidate test of the neighbour search, 4 items at a time
// (engine/candidate_filter.hpp), for CPUs with AVX2 but not AVX-512 (on
// AMD Zen 3 the one-at-a-time test was most of a rebuild). CMake compiles
// this file alone with the AVX2 instruction set (and, like every file,
// -ffp-contract=off: the distance is rounded as in the scalar test); the
// engine calls it only where the CPU supports it.
//
// The same structure as the 8-wide test, with what AVX2 lacks done
// otherwise: the comparisons' lane masks are taken to 4-bit integers
// (movemask) and combined there, and the passing items' positions are
// packed with the 4-lane compress table of core/simd_pack.hpp, one 16-byte
// store per pack (hence CandidateFilterFn's kSelPad).
#include <stdexcept>

#include "engine/candidate_filter.hpp"

#if defined(__AVX2__)
#include <immintrin.h>

#include <cstring>

#include "core/simd_pack.hpp"

namespace shz {

namespace {
// Four bytes from p, widened to int32 lanes (sign- or zero-extended).
inline __m128i load4_i8(const std::int8_t* p) {
  std::int32_t v;
  std::memcpy(&v, p, sizeof v);
  return _mm_cvtepi8_epi32(_mm_cvtsi32_si128(v));
}
inline __m128i load4_u8(const std::uint8_t* p) {
  std::int32_t v;
  std::memcpy(&v, p, sizeof v);
  return _mm_cvtepu8_epi32(_mm_cvtsi32_si128(v));
}
inline unsigned bits32(__m128i m) { return static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(m))); }
inline unsigned bits64(__m256i m) { return static_cast<unsigned>(_mm256_movemask_pd(_mm256_castsi256_pd(m))); }
}  // namespace

int filter_candidates_w4(const BinnedView& b, const CandidateQuery& q, const int* runs, int n_runs,
                         std::int32_t* sel) {
  const __m256d xi = _mm256_set1_pd(q.x), yi = _mm256_set1_pd(q.y), zi = _mm256_set1_pd(q.z);
  const __m256d ri = _mm256_set1_pd(q.radius), skin = _mm256_set1_pd(q.skin);
  const __m128i iv = _mm_set1_epi32(q.i), zero = _mm_setzero_si128();
  const __m256i idv = _mm256_set1_epi64x(q.id);
  const __m128i lane = _mm_setr_epi32(0, 1, 2, 3);
  // A free particle pairs with every item; a glued one with free ones only.
  const unsigned any_partner = q.free ? 0xFu : 0u;
  int m = 0;
  for (int k = 0; k < n_runs; ++k) {
    const int t1 = runs[2 * k + 1];
    for (int t = runs[2 * k]; t < t1; t += 4) {
      // Lanes past t1 read the next run or the padding (BinnedItems::kPad);
      // they are masked off.
      const unsigned live = t1 - t >= 4 ? 0xFu : (1u << (t1 - t)) - 1u;
      const __m256d dx = _mm256_sub_pd(_mm256_loadu_pd(b.x + t), xi);
      const __m256d dy = _mm256_sub_pd(_mm256_loadu_pd(b.y + t), yi);
      const __m256d dz = _mm256_sub_pd(_mm256_loadu_pd(b.z + t), zi);
      // (dx dx + dy dy) + dz dz and (R_i + R_j) + skin, as the scalar test.
      const __m256d d2 = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)), _mm256_mul_pd(dz, dz));
      const __m256d rc = _mm256_add_pd(_mm256_add_pd(ri, _mm256_loadu_pd(b.radius + t)), skin);
      const unsigned near =
          static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(d2, _mm256_mul_pd(rc, rc), _CMP_NGT_UQ)));  // !(d2 > rc^2)
      const __m128i j = _mm_loadu_si128(reinterpret_cast<const __m128i*>(b.j + t));
      const __m256i id = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(b.id + t));
      const unsigned direct = bits32(_mm_cmpeq_epi32(load4_i8(b.image + t), zero));
      const unsigned j_above = bits32(_mm_cmpgt_epi32(j, iv));
      const unsigned j_is_i = bits32(_mm_cmpeq_epi32(j, iv));
      const unsigned id_below = bits64(_mm256_cmpgt_epi64(idv, id));  // id_i > id_j
      const unsigned ordered = (direct & j_above) | (~direct & ~j_is_i & ~id_below);
      const unsigned movable = any_partner | ~bits32(_mm_cmpeq_epi32(load4_u8(b.free + t), zero));
      const unsigned pass = near & ordered & movable & live;
      const __m128i ts = _mm_add_epi32(lane, _mm_set1_epi32(t));
      const __m128i perm = _mm_load_si128(reinterpret_cast<const __m128i*>(simd_detail::kCompress4.d32[pass]));
      _mm_storeu_ps(reinterpret_cast<float*>(sel + m), _mm_permutevar_ps(_mm_castsi128_ps(ts), perm));
      m += __builtin_popcount(pass);
    }
  }
  return m;
}

bool filter_candidates_w4_built() { return true; }

}  // namespace shz
#else
namespace shz {
int filter_candidates_w4(const BinnedView&, const CandidateQuery&, const int*, int, std::int32_t*) {
  throw std::logic_error("candidate filter avx2: not built");
}
bool filter_candidates_w4_built() { return false; }
}  // namespace shz
#endif
