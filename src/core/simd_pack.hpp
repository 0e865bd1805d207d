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

#include <cstring>

namespace shz {

// The vector type of W doubles (GCC ignores a vector_size that depends on
// a template parameter, so each width is spelled out).
template <int W> struct DoubleVector;
template <> struct DoubleVector<2> { typedef double type __attribute__((vector_size(16))); };
template <> struct DoubleVector<4> { typedef double type __attribute__((vector_size(32))); };
template <> struct DoubleVector<8> { typedef double type __attribute__((vector_size(64))); };

template <int W>
struct Pack {
  using V = typename DoubleVector<W>::type;
  V v;

  Pack() = default;
  constexpr Pack(V x) : v(x) {}
  Pack(double s) { for (int l = 0; l < W; ++l) v[l] = s; }  // broadcast
  static Pack load(const double* p) { Pack r; std::memcpy(&r.v, p, sizeof(V)); return r; }
  void store(double* p) const { std::memcpy(p, &v, sizeof(V)); }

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
