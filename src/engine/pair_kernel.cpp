#include "engine/pair_kernel.hpp"

#include <stdexcept>

#include "engine/pair_kernel_impl.hpp"
#include "engine/wall_kernel_impl.hpp"
#if defined(__SSE2__)
#include "core/simd_pack.hpp"
#endif

// The baseline widths: plain doubles (W = 1) and SSE2 packs (W = 2, part of
// every x86-64 CPU); the wider ones live in pair_kernel_avx2.cpp and
// pair_kernel_avx512.cpp. The same holds for the wall kernel (wall_forces_w*,
// engine/wall_kernel.hpp). This file also picks a pair kernel at run time.

namespace shz {

void pair_forces_w1(const PairKernelArgs& g, long q0, long q1) {
  pair_kernel_detail::pair_forces<1, double>(g, q0, q1);
}
void wall_forces_w1(const WallKernelArgs& g) { wall_kernel_detail::wall_forces<1, double>(g); }

#if defined(__SSE2__)
void pair_forces_w2(const PairKernelArgs& g, long q0, long q1) {
  pair_kernel_detail::pair_forces<2, Pack<2>>(g, q0, q1);
}
void wall_forces_w2(const WallKernelArgs& g) { wall_kernel_detail::wall_forces<2, Pack<2>>(g); }
#else
void pair_forces_w2(const PairKernelArgs&, long, long) { throw std::logic_error("pair kernel sse2: not built"); }
void wall_forces_w2(const WallKernelArgs&) { throw std::logic_error("wall kernel sse2: not built"); }
#endif

bool pair_forces_w2_built() {
#if defined(__SSE2__)
  return true;
#else
  return false;
#endif
}

namespace {
bool built_for(PairKernel k) {
  switch (k) {
    case PairKernel::SSE2: return pair_forces_w2_built();
    case PairKernel::AVX2: return pair_forces_w4_built();
    case PairKernel::AVX512: return pair_forces_w8_built();
    default: return true;
  }
}
}  // namespace

bool pair_kernel_supported(PairKernel k) {
  if (k == PairKernel::Auto || k == PairKernel::Scalar) return true;
  if (!built_for(k)) return false;
#if defined(__x86_64__) || defined(__i386__)
  // libgcc's check includes the OS's consent (XCR0) for the wide registers.
  switch (k) {
    case PairKernel::SSE2: return __builtin_cpu_supports("sse2");
    case PairKernel::AVX2: return __builtin_cpu_supports("avx2");
    case PairKernel::AVX512: return __builtin_cpu_supports("avx512f");
    default: return false;
  }
#else
  return false;
#endif
}

PairKernel resolve_pair_kernel(PairKernel k) {
  if (k != PairKernel::Auto) return k;
  for (PairKernel c : {PairKernel::AVX512, PairKernel::AVX2, PairKernel::SSE2})
    if (pair_kernel_supported(c)) return c;
  return PairKernel::Scalar;
}

PairKernelFn pair_kernel_function(PairKernel k) {
  k = resolve_pair_kernel(k);
  if (!pair_kernel_supported(k))
    throw std::invalid_argument(std::string("pair kernel '") + pair_kernel_name(k) +
                                "' is not supported by this CPU or build (choices here: auto, scalar" +
                                (pair_kernel_supported(PairKernel::SSE2) ? ", sse2" : "") +
                                (pair_kernel_supported(PairKernel::AVX2) ? ", avx2" : "") +
                                (pair_kernel_supported(PairKernel::AVX512) ? ", avx512" : "") + ")");
  switch (k) {
    case PairKernel::SSE2: return &pair_forces_w2;
    case PairKernel::AVX2: return &pair_forces_w4;
    case PairKernel::AVX512: return &pair_forces_w8;
    default: return &pair_forces_w1;
  }
}

const char* pair_kernel_name(PairKernel k) {
  switch (k) {
    case PairKernel::Auto: return "auto";
    case PairKernel::Scalar: return "scalar";
    case PairKernel::SSE2: return "sse2";
    case PairKernel::AVX2: return "avx2";
    case PairKernel::AVX512: return "avx512";
  }
  return "?";
}

PairKernel parse_pair_kernel(const std::string& name) {
  for (PairKernel k : {PairKernel::Auto, PairKernel::Scalar, PairKernel::SSE2, PairKernel::AVX2, PairKernel::AVX512})
    if (name == pair_kernel_name(k)) return k;
  throw std::invalid_argument("unknown pair kernel '" + name + "' (choices: auto, scalar, sse2, avx2, avx512)");
}

PairKernel parse_supported_pair_kernel(const std::string& name) {
  const PairKernel k = parse_pair_kernel(name);
  if (!pair_kernel_supported(k))
    throw std::invalid_argument("pair kernel '" + name + "' is not supported by this CPU or build (use auto)");
  return k;
}

}  // namespace shz
