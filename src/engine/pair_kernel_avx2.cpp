// The pair loop and the wall kernel on 4-lane packs (engine/pair_kernel_impl.hpp,
// engine/wall_kernel_impl.hpp). CMake compiles
// this file alone with the avx2 instruction set and -ffp-contract=off; the
// engine calls it only where the CPU supports it (pair_kernel.cpp).
#include <stdexcept>

#include "engine/pair_kernel.hpp"
#include "engine/wall_kernel.hpp"

#if defined(__AVX2__)
#include "core/simd_pack.hpp"
#include "engine/pair_kernel_impl.hpp"
#include "engine/wall_kernel_impl.hpp"

namespace shz {
void pair_forces_w4(const PairKernelArgs& g, long q0, long q1) {
  pair_kernel_detail::pair_forces<4, Pack<4>>(g, q0, q1);
}
void wall_forces_w4(const WallKernelArgs& g) { wall_kernel_detail::wall_forces<4, Pack<4>>(g); }
bool pair_forces_w4_built() { return true; }
}  // namespace shz
#else
namespace shz {
void pair_forces_w4(const PairKernelArgs&, long, long) { throw std::logic_error("pair kernel avx2: not built"); }
void wall_forces_w4(const WallKernelArgs&) { throw std::logic_error("wall kernel: not built"); }
bool pair_forces_w4_built() { return false; }
}  // namespace shz
#endif
