#pragma once
// W doubles in one SIMD register (W = 2: SSE2, 4: AVX, 8: AVX-512), with
// the operations of core/lane_math.hpp, so that the templated contact law
// runs on W contacts at once. Built on GCC/Clang vector extensions; only
// the square root needs an instruction-set intrinsic. Include this only in
// translation units compiled for the matching instruction set (see
// src/engine/pair_kernel_*.cpp and CMakeLists.txt) and with
// -ffp-contract=off: then every lane rounds exactly like the scalar code
// (IEEE + - * / and sqrt are correctly rounded, and nothing is fused), which
// is what keeps results independent of the kernel chosen.
//
// Hand-written rather than taken from a library: Debian 12 has no
// std::experimental::simd with AVX-512 doubles in GCC 12's libstdc++ that
// we could rely on for bit-exact, FMA-free code, and xsimd/Vc would add a
// dependency for ~80 lines.
#include <immintrin.h>

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace shz {

namespace simd_detail {
// For a 4-lane compress (Pack<4>::compress_store) without AVX-512: per
// lane mask (bit l: lane l kept), the lanes kept, in order, first. As int32
// lane numbers for the 8 x 32-bit permute of 4 doubles (lane l is 32-bit
// lanes 2l, 2l + 1), and as 32-bit lanes for the 4 x 32-bit one of 4 int32.
// The lanes past the kept ones are don't-cares (0).
constexpr int compress_lane(unsigned bits, int k) {
  for (int l = 0; l < 4; ++l)
    if ((bits >> l) & 1u) {
      if (k == 0) return l;
      --k;
    }
  return 0;
}
struct Compress4Tables {
  alignas(32) std::int32_t d64[16][8];
  alignas(16) std::int32_t d32[16][4];
  constexpr Compress4Tables() : d64{}, d32{} {
    for (unsigned b = 0; b < 16; ++b)
      for (int k = 0; k < 4; ++k) {
        d64[b][2 * k] = 2 * compress_lane(b, k);
        d64[b][2 * k + 1] = 2 * compress_lane(b, k) + 1;
        d32[b][k] = compress_lane(b, k);
      }
  }
};
inline constexpr Compress4Tables kCompress4{};
}  // namespace simd_detail

// The vector type of W doubles (GCC ignores a vector_size that depends on
// a template parameter, so each width is spelled out).
template <int W> struct DoubleVector;
template <> struct DoubleVector<2> { typedef double type __attribute__((vector_size(16))); };
template <> struct DoubleVector<4> { typedef double type __attribute__((vector_size(32))); };
template <> struct DoubleVector<8> { typedef double type __attribute__((vector_size(64))); };

template <int W> struct IndexVector;  // W int32
template <> struct IndexVector<2> { typedef int type __attribute__((vector_size(8))); };
template <> struct IndexVector<4> { typedef int type __attribute__((vector_size(16))); };
template <> struct IndexVector<8> { typedef int type __attribute__((vector_size(32))); };
template <int W> struct ByteVector;   // W int8
template <> struct ByteVector<2> { typedef signed char type __attribute__((vector_size(2))); };
template <> struct ByteVector<4> { typedef signed char type __attribute__((vector_size(4))); };
template <> struct ByteVector<8> { typedef signed char type __attribute__((vector_size(8))); };

template <int W>
struct Pack {
  using V = typename DoubleVector<W>::type;
  using Index = typename IndexVector<W>::type;
  V v;

  Pack() = default;
  constexpr Pack(V x) : v(x) {}
  // Broadcast. With the instruction set's set1 where there is one: GCC 12
  // compiles the element loop to W masked broadcasts, one per lane.
  Pack(double s) {
    if constexpr (W == 8) {
#if defined(__AVX512F__)
      v = (V)_mm512_set1_pd(s);
      return;
#endif
    } else if constexpr (W == 4) {
#if defined(__AVX__)
      v = (V)_mm256_set1_pd(s);
      return;
#endif
    } else {
      v = (V)_mm_set1_pd(s);
      return;
    }
    for (int l = 0; l < W; ++l) v[l] = s;
  }
  static Pack load(const double* p) { Pack r; std::memcpy(&r.v, p, sizeof(V)); return r; }
  void store(double* p) const { std::memcpy(p, &v, sizeof(V)); }

  // W indices from memory; base[idx[l]] per lane (hardware gathers where
  // the instruction set has them: they avoid the store-forwarding stall of
  // building a vector from W scalar stores; the masked forms with every lane
  // on, as the plain ones trip GCC 12's -Wmaybe-uninitialized); W int8
  // converted to doubles.
  static Index load_index(const std::int32_t* p) { Index r; std::memcpy(&r, p, sizeof(Index)); return r; }
  static Pack gather(const double* base, const Index& idx) {
    if constexpr (W == 8) {
#if defined(__AVX512F__)
      return Pack((V)_mm512_mask_i32gather_pd(_mm512_setzero_pd(), (__mmask8)0xFF, (__m256i)idx, base, 8));
#endif
    } else if constexpr (W == 4) {
#if defined(__AVX__)
      // Four loads into halves and one insert, not vgatherdpd: AVX2-only
      // CPUs (AMD Zen 3) have slow gathers (docs/performance.md, "The pair loop").
      const __m128d lo = _mm_loadh_pd(_mm_load_sd(base + idx[0]), base + idx[1]);
      const __m128d hi = _mm_loadh_pd(_mm_load_sd(base + idx[2]), base + idx[3]);
      return Pack((V)_mm256_insertf128_pd(_mm256_castpd128_pd256(lo), hi, 1));
#endif
    }
    Pack r;
    for (int l = 0; l < W; ++l) r.v[l] = base[idx[l]];
    return r;
  }
  static Index gather(const std::int32_t* base, const Index& idx) {
    if constexpr (W == 8) {
#if defined(__AVX2__)
      return (Index)_mm256_mask_i32gather_epi32(_mm256_setzero_si256(), base, (__m256i)idx, _mm256_set1_epi32(-1), 4);
#endif
    } else if constexpr (W == 4) {
#if defined(__AVX__)
      // Element loads, as for the doubles above.
      return (Index)_mm_setr_epi32(base[idx[0]], base[idx[1]], base[idx[2]], base[idx[3]]);
#endif
    }
    Index r;
    for (int l = 0; l < W; ++l) r[l] = base[idx[l]];
    return r;
  }
  // x, y, z of W consecutive 3-double records at p (p[3 l], p[3 l + 1],
  // p[3 l + 2] into lane l): contiguous loads and permutes with AVX-512,
  // lane by lane otherwise.
  static void load_xyz(const double* p, Pack& x, Pack& y, Pack& z) {
    if constexpr (W == 8) {
#if defined(__AVX512F__)
      const __m512d l0 = _mm512_loadu_pd(p), l1 = _mm512_loadu_pd(p + 8), l2 = _mm512_loadu_pd(p + 16);
      // Lanes 0..7 of (l0, l1) are 0..7, 8..15; the second step takes 8..15 from l2.
      const __m512d tx = _mm512_permutex2var_pd(l0, _mm512_setr_epi64(0, 3, 6, 9, 12, 15, 0, 0), l1);
      const __m512d ty = _mm512_permutex2var_pd(l0, _mm512_setr_epi64(1, 4, 7, 10, 13, 0, 0, 0), l1);
      const __m512d tz = _mm512_permutex2var_pd(l0, _mm512_setr_epi64(2, 5, 8, 11, 14, 0, 0, 0), l1);
      x = Pack((V)_mm512_permutex2var_pd(tx, _mm512_setr_epi64(0, 1, 2, 3, 4, 5, 10, 13), l2));
      y = Pack((V)_mm512_permutex2var_pd(ty, _mm512_setr_epi64(0, 1, 2, 3, 4, 8, 11, 14), l2));
      z = Pack((V)_mm512_permutex2var_pd(tz, _mm512_setr_epi64(0, 1, 2, 3, 4, 9, 12, 15), l2));
      return;
#endif
    } else if constexpr (W == 4) {
#if defined(__AVX__)
      records4(p, p + 3, p + 6, p + 9, x, y, z);
      return;
#endif
    }
    alignas(64) double t[3][W];
    for (int l = 0; l < W; ++l) {
      t[0][l] = p[3 * l];
      t[1][l] = p[3 * l + 1];
      t[2][l] = p[3 * l + 2];
    }
    x = load(t[0]);
    y = load(t[1]);
    z = load(t[2]);
  }
  // x, y, z of the 3-double records base + 3 idx[l] into lane l.
  static void gather_xyz(const double* base, const std::int32_t* idx, Pack& x, Pack& y, Pack& z) {
    if constexpr (W == 8) {
#if defined(__AVX512F__)
      // Two records per register ([x y z 0 x' y' z' 0]: masked loads, which
      // touch only their lanes' memory; the second one addressed 4 doubles
      // before its record so that it lands in lanes 4..6, by integer
      // arithmetic, as that address may lie before the array), then two
      // rounds of two-register permutes: 8 loads and 7 permutes instead of
      // 3 gathers, which are slower (docs/performance.md, "The pair loop").
      const std::uintptr_t at = reinterpret_cast<std::uintptr_t>(base);
      auto two = [&](int l) {
        const __m512d r = _mm512_maskz_loadu_pd(0x07, base + 3 * idx[l]);
        const std::uintptr_t second = at + 24 * static_cast<std::uintptr_t>(idx[l + 1]) - 32;
        return _mm512_mask_loadu_pd(r, 0x70, reinterpret_cast<const double*>(second));
      };
      const __m512d r01 = two(0), r23 = two(2), r45 = two(4), r67 = two(6);
      const __m512i xy = _mm512_setr_epi64(0, 4, 8, 12, 1, 5, 9, 13), zz = _mm512_setr_epi64(2, 6, 10, 14, 2, 6, 10, 14);
      const __m512d a = _mm512_permutex2var_pd(r01, xy, r23), c = _mm512_permutex2var_pd(r45, xy, r67);
      const __m512d b = _mm512_permutex2var_pd(r01, zz, r23), d = _mm512_permutex2var_pd(r45, zz, r67);
      const __m512i lo = _mm512_setr_epi64(0, 1, 2, 3, 8, 9, 10, 11), hi = _mm512_setr_epi64(4, 5, 6, 7, 12, 13, 14, 15);
      x = Pack((V)_mm512_permutex2var_pd(a, lo, c));
      y = Pack((V)_mm512_permutex2var_pd(a, hi, c));
      z = Pack((V)_mm512_permutex2var_pd(b, lo, d));
      return;
#endif
    } else if constexpr (W == 4) {
#if defined(__AVX__)
      // 4 record loads and a transpose instead of 3 gathers (slow on
      // AVX2-only CPUs; docs/performance.md, "The pair loop").
      records4(base + 3 * static_cast<std::ptrdiff_t>(idx[0]), base + 3 * static_cast<std::ptrdiff_t>(idx[1]),
               base + 3 * static_cast<std::ptrdiff_t>(idx[2]), base + 3 * static_cast<std::ptrdiff_t>(idx[3]), x, y, z);
      return;
#endif
    }
    const Index i = load_index(idx);
    const Index i3 = i + i + i;
    x = gather(base, i3);
    y = gather(base + 1, i3);
    z = gather(base + 2, i3);
  }
#if defined(__AVX__)
  // x, y, z of the 3-double records at r0 .. r3 into lanes 0 .. 3: one
  // masked load per record (lanes 0-2: the masked-off lane touches no
  // memory, so a record at an array's end reads nothing past it), then a
  // 4 x 4 transpose of which the fourth row is dropped.
  static void records4(const double* r0, const double* r1, const double* r2, const double* r3, Pack& x, Pack& y,
                       Pack& z) requires(W == 4) {
    const __m256i m = _mm256_setr_epi64x(-1, -1, -1, 0);
    const __m256d l0 = _mm256_maskload_pd(r0, m), l1 = _mm256_maskload_pd(r1, m);
    const __m256d l2 = _mm256_maskload_pd(r2, m), l3 = _mm256_maskload_pd(r3, m);
    const __m256d xz01 = _mm256_unpacklo_pd(l0, l1);  // x0 x1 z0 z1
    const __m256d y01 = _mm256_unpackhi_pd(l0, l1);   // y0 y1 -  -
    const __m256d xz23 = _mm256_unpacklo_pd(l2, l3);  // x2 x3 z2 z3
    const __m256d y23 = _mm256_unpackhi_pd(l2, l3);   // y2 y3 -  -
    x = Pack((V)_mm256_permute2f128_pd(xz01, xz23, 0x20));
    y = Pack((V)_mm256_permute2f128_pd(y01, y23, 0x20));
    z = Pack((V)_mm256_permute2f128_pd(xz01, xz23, 0x31));
  }
#endif
  // table[idx[l]] per lane for a table of at most W entries: a register
  // permute with AVX-512, a gather otherwise.
  static Pack lookup(const double* table, const Index& idx) {
    if constexpr (W == 8) {
#if defined(__AVX512F__)
      // The masked forms with every lane on: the plain ones' undefined
      // operands trip GCC 12's -Wmaybe-uninitialized.
      const __m512i i64 = _mm512_maskz_cvtepi32_epi64((__mmask8)0xFF, (__m256i)idx);
      return Pack((V)_mm512_maskz_permutexvar_pd((__mmask8)0xFF, i64, _mm512_loadu_pd(table)));
#endif
    }
    return gather(table, idx);
  }
  static Pack from_bytes(const std::int8_t* p) {
    typename ByteVector<W>::type b;
    std::memcpy(&b, p, sizeof b);
    return Pack(__builtin_convertvector(b, V));
  }

  // Lanes where a > b (a >= b) as bits (lane l is bit l; NaN compares
  // false, as in scalar code).
  static unsigned greater_bits(const Pack& a, const Pack& b) { return compare_bits<_CMP_GT_OQ>(a, b); }
  static unsigned greater_equal_bits(const Pack& a, const Pack& b) { return compare_bits<_CMP_GE_OQ>(a, b); }
  template <int kCmp>
  static unsigned compare_bits(const Pack& a, const Pack& b) {
    static_assert(kCmp == _CMP_GT_OQ || kCmp == _CMP_GE_OQ, "greater or greater-equal");
    if constexpr (W == 8) {
#if defined(__AVX512F__)
      return _mm512_cmp_pd_mask((__m512d)a.v, (__m512d)b.v, kCmp);
#endif
    } else if constexpr (W == 4) {
#if defined(__AVX__)
      return static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd((__m256d)a.v, (__m256d)b.v, kCmp)));
#endif
    } else {
      const __m128d c = kCmp == _CMP_GT_OQ ? _mm_cmpgt_pd((__m128d)a.v, (__m128d)b.v)
                                           : _mm_cmpge_pd((__m128d)a.v, (__m128d)b.v);
      return static_cast<unsigned>(_mm_movemask_pd(c));
    }
    unsigned bits = 0;
    for (int l = 0; l < W; ++l)
      bits |= static_cast<unsigned>(kCmp == _CMP_GT_OQ ? a.v[l] > b.v[l] : a.v[l] >= b.v[l]) << l;
    return bits;
  }
  // The lanes whose bit is set, in lane order, to dst[0 .. popcount(bits));
  // dst must have room for W values (the rest of them is overwritten).
  void compress_store(double* dst, unsigned bits) const {
    if constexpr (W == 8) {
#if defined(__AVX512F__)
      _mm512_storeu_pd(dst, _mm512_maskz_compress_pd(static_cast<__mmask8>(bits), (__m512d)v));
      return;
#endif
    } else if constexpr (W == 4) {
#if defined(__AVX2__)
      // A table permute (AVX2 has no compress) instead of the lane-by-lane
      // copy through memory below.
      const __m256i perm = _mm256_load_si256(reinterpret_cast<const __m256i*>(simd_detail::kCompress4.d64[bits & 15u]));
      _mm256_storeu_ps(reinterpret_cast<float*>(dst), _mm256_permutevar8x32_ps(_mm256_castpd_ps((__m256d)v), perm));
      return;
#endif
    }
    alignas(64) double t[W];
    store(t);
    int n = 0;
    for (int l = 0; l < W; ++l) {
      dst[n] = t[l];
      n += static_cast<int>((bits >> l) & 1u);
    }
  }
  static void compress_store(std::int32_t* dst, unsigned bits, const Index& idx) {
    if constexpr (W == 8) {
#if defined(__AVX512F__)
      // AVX512F compresses 16 int32 lanes; the upper 8 are masked off. (The
      // masked insert and extract: the plain ones' undefined operands trip
      // GCC 12's -Wmaybe-uninitialized.)
      const __m512i zero = _mm512_setzero_si512();
      const __m512i wide = _mm512_mask_inserti64x4(zero, (__mmask8)0xFF, zero, (__m256i)idx, 0);
      const __m512i packed = _mm512_maskz_compress_epi32(static_cast<__mmask16>(bits), wide);
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst),
                          _mm512_mask_extracti64x4_epi64(_mm256_setzero_si256(), (__mmask8)0xFF, packed, 0));
      return;
#endif
    } else if constexpr (W == 4) {
#if defined(__AVX__)
      const __m128i perm = _mm_load_si128(reinterpret_cast<const __m128i*>(simd_detail::kCompress4.d32[bits & 15u]));
      _mm_storeu_ps(reinterpret_cast<float*>(dst), _mm_permutevar_ps(_mm_castsi128_ps((__m128i)idx), perm));
      return;
#endif
    }
    int n = 0;
    for (int l = 0; l < W; ++l) {
      dst[n] = idx[l];
      n += static_cast<int>((bits >> l) & 1u);
    }
  }

  Pack& operator+=(const Pack& o) { v += o.v; return *this; }
  Pack& operator-=(const Pack& o) { v -= o.v; return *this; }
  Pack& operator*=(const Pack& o) { v *= o.v; return *this; }
  friend Pack operator+(Pack a, const Pack& b) { return a.v + b.v; }
  friend Pack operator-(Pack a, const Pack& b) { return a.v - b.v; }
  friend Pack operator*(Pack a, const Pack& b) { return a.v * b.v; }
  friend Pack operator/(Pack a, const Pack& b) { return a.v / b.v; }
  friend Pack operator-(const Pack& a) { return -a.v; }

  using MaskV = decltype(V{} > V{});
  struct Mask {
    MaskV m;
  };
  friend Mask operator>(const Pack& a, const Pack& b) { return {a.v > b.v}; }
  friend Mask operator==(const Pack& a, const Pack& b) { return {a.v == b.v}; }
  friend Pack select(const Mask& m, const Pack& a, const Pack& b) { return m.m ? a.v : b.v; }
  friend Pack sqrt_of(const Pack& a) {
    if constexpr (W == 8) {
#if defined(__AVX512F__)
      // The masked form with every lane on: _mm512_sqrt_pd's undefined
      // pass-through operand trips GCC 12's -Wmaybe-uninitialized.
      return Pack((V)_mm512_mask_sqrt_pd((__m512d)a.v, (__mmask8)0xFF, (__m512d)a.v));
#else
      static_assert(W != 8, "Pack<8> needs a translation unit compiled with -mavx512f");
#endif
    } else if constexpr (W == 4) {
#if defined(__AVX__)
      return Pack((V)_mm256_sqrt_pd((__m256d)a.v));
#else
      static_assert(W != 4, "Pack<4> needs a translation unit compiled with -mavx");
#endif
    } else {
      static_assert(W == 2, "Pack: widths 2, 4 and 8 only");
      return Pack((V)_mm_sqrt_pd((__m128d)a.v));
    }
  }
};

}  // namespace shz
