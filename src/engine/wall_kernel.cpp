#include "engine/wall_kernel.hpp"

#include <stdexcept>

namespace shz {

WallKernelFn wall_kernel_function(PairKernel k) {
  switch (k) {
    case PairKernel::Scalar: return wall_forces_w1;
    case PairKernel::SSE2: return wall_forces_w2;
    case PairKernel::AVX2: return wall_forces_w4;
    case PairKernel::AVX512: return wall_forces_w8;
    default: throw std::invalid_argument("wall kernel: resolve the pair kernel first");
  }
}

}  // namespace shz
