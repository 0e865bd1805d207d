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

#include <cstdint>
#include <cstring>

namespace shz {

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
  Pack(double s) { for (int l = 0; l < W; ++l) v[l] = s; }  // broadcast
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
#if defined(__AVX2__)
      return Pack((V)_mm256_mask_i32gather_pd(_mm256_setzero_pd(), base, (__m128i)idx,
                                              _mm256_castsi256_pd(_mm256_set1_epi64x(-1)), 8));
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
#if defined(__AVX2__)
      return (Index)_mm_mask_i32gather_epi32(_mm_setzero_si128(), base, (__m128i)idx, _mm_set1_epi32(-1), 4);
#endif
    }
    Index r;
    for (int l = 0; l < W; ++l) r[l] = base[idx[l]];
    return r;
  }
  static Pack from_bytes(const std::int8_t* p) {
    typename ByteVector<W>::type b;
    std::memcpy(&b, p, sizeof b);
    return Pack(__builtin_convertvector(b, V));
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
