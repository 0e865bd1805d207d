// The pair loop and the wall kernel on 8-lane packs (engine/pair_kernel_impl.hpp,
// engine/wall_kernel_impl.hpp). CMake compiles
// this file alone with the avx512 instruction set and -ffp-contract=off; the
// engine calls it only where the CPU supports it (pair_kernel.cpp).
#include <stdexcept>

#include "engine/pair_kernel.hpp"
#include "engine/wall_kernel.hpp"

#if defined(__AVX512F__)
#include "core/simd_pack.hpp"
#include "engine/pair_kernel_impl.hpp"
#include "engine/wall_kernel_impl.hpp"

namespace shz {
void pair_forces_w8(const PairKernelArgs& g, long q0, long q1) {
  pair_kernel_detail::pair_forces<8, Pack<8>>(g, q0, q1);
}
void wall_forces_w8(const WallKernelArgs& g) { wall_kernel_detail::wall_forces<8, Pack<8>>(g); }
bool pair_forces_w8_built() { return true; }
}  // namespace shz
#else
namespace shz {
void pair_forces_w8(const PairKernelArgs&, long, long) { throw std::logic_error("pair kernel avx512: not built"); }
void wall_forces_w8(const WallKernelArgs&) { throw std::logic_error("wall kernel: not built"); }
bool pair_forces_w8_built() { return false; }
}  // namespace shz
#endif
