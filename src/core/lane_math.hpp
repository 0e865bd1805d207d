#pragma once
// The few operations that templated physics code (contact/contact_law.hpp)
// needs beyond + - * / and comparisons, for plain doubles. The SIMD packs of
// core/simd_pack.hpp provide the same names for their lanes (found by
// argument-dependent lookup), so one source serves both and every lane
// computes exactly what the double version computes.
#include <cmath>

#include "core/vec3.hpp"

namespace shz {

inline double select(bool m, double a, double b) { return m ? a : b; }
inline double sqrt_of(double x) { return std::sqrt(x); }

// Lane-wise choice between two vectors: m true (per lane) takes a.
template <class M, class T>
inline TVec3<T> select(const M& m, const TVec3<T>& a, const TVec3<T>& b) {
  return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}

}  // namespace shz
