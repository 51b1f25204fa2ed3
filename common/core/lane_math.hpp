// Vector arithmetic over lanes, and the width-1 lane type: what a kernel written once for
// several instruction sets (core/simd_lanes.hpp) needs to be compiled as plain scalar code
// too. A lane set L names its vector type L::V and its mask type L::M; V3<L> holds three
// vectors, one per component, and the operations below keep Eigen's order for Vector3d,
// so that every lane rounds as the scalar code: sums (x + y) + z; cross as in OrthoMethods.
#pragma once

#include <cmath>

namespace gouge::simd {

/// One double per lane: the scalar instantiation of a lanes kernel, its readable reference
/// (a mask is a bool, select is ?:).
struct Scalar {
  using V = double;
  using M = bool;
  static constexpr int width = 1;
  static V load(const double* p) { return *p; }
  static void store(double* p, V v) { *p = v; }
  static V splat(double a) { return a; }
  static V zero() { return 0; }
  static V sqrt(V a) { return std::sqrt(a); }
  static V abs(V a) { return std::fabs(a); }
  static M greater(V a, V b) { return a > b; }
  static M less(V a, V b) { return a < b; }
  static M equal(V a, V b) { return a == b; }
  static M not_equal(V a, V b) { return a != b; }
  static M both(M a, M b) { return a && b; }
  static bool any(M mask) { return mask; }
  static M negate(M mask) { return !mask; }
  static V select(M mask, V a, V b) { return mask ? a : b; }
};

/// Three vectors of lanes, one per component (the lane type is named through its lane set:
/// a vector type as a template argument would lose its attributes).
template <class L>
struct V3 {
  typename L::V x, y, z;
};

template <class L>
[[gnu::always_inline]] inline typename L::V dot(const V3<L>& a, const V3<L>& b) {
  return (a.x * b.x + a.y * b.y) + a.z * b.z;
}
template <class L>
[[gnu::always_inline]] inline V3<L> cross(const V3<L>& a, const V3<L>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class L>
[[gnu::always_inline]] inline V3<L> scale(typename L::V s, const V3<L>& a) {
  return {s * a.x, s * a.y, s * a.z};
}
template <class L>
[[gnu::always_inline]] inline V3<L> add(const V3<L>& a, const V3<L>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class L>
[[gnu::always_inline]] inline V3<L> sub(const V3<L>& a, const V3<L>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}

} // namespace gouge::simd
