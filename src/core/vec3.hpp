#pragma once
// Small 3-vector used everywhere. Plain aggregate, constexpr-friendly and
// usable from device code later (no allocation, no virtuals).
//
// It is a template over the component type so that the contact law can run
// on SIMD packs (core/simd_pack.hpp: one lane per contact) with the same
// code as on doubles; Vec3 (doubles) is what everything else uses. The
// operators are hidden friends, so arguments convert implicitly as for
// plain functions (2 * v, v * 0.5f).
#include <cmath>

namespace shz {

template <class T>
struct TVec3 {
  T x{}, y{}, z{};

  constexpr TVec3& operator+=(const TVec3& o) { x += o.x; y += o.y; z += o.z; return *this; }
  constexpr TVec3& operator-=(const TVec3& o) { x -= o.x; y -= o.y; z -= o.z; return *this; }
  constexpr TVec3& operator*=(const T& s) { x *= s; y *= s; z *= s; return *this; }

  friend constexpr TVec3 operator+(TVec3 a, const TVec3& b) { return a += b; }
  friend constexpr TVec3 operator-(TVec3 a, const TVec3& b) { return a -= b; }
  friend constexpr TVec3 operator-(const TVec3& a) { return {-a.x, -a.y, -a.z}; }
  friend constexpr TVec3 operator*(TVec3 a, const T& s) { return a *= s; }
  friend constexpr TVec3 operator*(const T& s, TVec3 a) { return a *= s; }
  friend constexpr T dot(const TVec3& a, const TVec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
  friend constexpr TVec3 cross(const TVec3& a, const TVec3& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
  }
  friend constexpr T norm2(const TVec3& a) { return dot(a, a); }
};

using Vec3 = TVec3<double>;

inline double norm(const Vec3& a) { return std::sqrt(norm2(a)); }
constexpr bool operator==(const Vec3& a, const Vec3& b) { return a.x == b.x && a.y == b.y && a.z == b.z; }

// Rotation about the z axis by a fixed angle, with cos/sin precomputed.
struct RotZ {
  double c = 1, s = 0;
  static RotZ angle(double a) { return {std::cos(a), std::sin(a)}; }
  constexpr RotZ inverse() const { return {c, -s}; }
  constexpr Vec3 operator()(const Vec3& v) const { return {c * v.x - s * v.y, s * v.x + c * v.y, v.z}; }
};

}  // namespace shz
