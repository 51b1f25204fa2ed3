// The body of interior_cell_volumes for any lane type of core/simd_lanes.hpp. Included only
// by cell_volume_batch.cpp (SSE2), cell_volume_batch_avx2.cpp (AVX2) and
// cell_volume_batch_avx512.cpp (AVX-512).
#pragma once

#include "core/simd_lanes.hpp"
#include "pfv/cell_volume_batch.hpp"
#include "pfv/cephes_atan.hpp"

namespace gouge::pfv::cell_volume_kernel {

using simd::cross;
using simd::dot;
using simd::sub;
using simd::V3;

/// upper_atan2 (pore_geometry.cpp) lane by lane: both branches computed, then selected.
template <class L>
[[gnu::always_inline]] inline typename L::V upper_atan2(typename L::V y, typename L::V x) {
  using V = typename L::V;
  using namespace cephes_atan;
  const V zero = L::zero(), pi = L::splat(kPi);
  const V ax = L::abs(x);
  const V steep = L::greater(y, ax);
  const V num = L::select(steep, ax, y), den = L::select(steep, y, ax);
  const V negative_x = L::less(x, zero);
  const V special = L::negate(L::greater(den, zero));
  const V special_value =
      L::select(L::equal(den, zero), L::select(negative_x, pi, zero), den + num);
  const V upper = L::greater(num, L::splat(kTanPi8) * den);
  const V t = L::select(upper, num - den, num) / L::select(upper, num + den, den);
  const V z = t * t;
  const V p =
      (((L::splat(kP[0]) * z + L::splat(kP[1])) * z + L::splat(kP[2])) * z + L::splat(kP[3])) * z +
      L::splat(kP[4]);
  const V q = ((((z + L::splat(kQ[0])) * z + L::splat(kQ[1])) * z + L::splat(kQ[2])) * z +
               L::splat(kQ[3])) *
                  z +
              L::splat(kQ[4]);
  V a = t + t * z * p / q;
  a = L::select(upper, a + L::splat(0.25 * kPi), a);
  a = L::select(steep, L::splat(0.5 * kPi) - a, a);
  return L::select(special, special_value, L::select(negative_x, pi - a, a));
}

template <class L>
[[gnu::always_inline]] inline void volumes(CellVolumeBatch& b, double min_fluid_fraction) {
  using V = typename L::V;
  const V two = L::splat(2.0), three = L::splat(3.0), six = L::splat(6.0);
  const V fraction = L::splat(min_fluid_fraction);
  for (int l = 0; l < CellVolumeBatch::capacity; l += L::width) {
    V3<L> x[4];
    for (int k = 0; k < 4; ++k)
      x[k] = {L::load(b.x[k] + l), L::load(b.y[k] + l), L::load(b.z[k] + l)};
    // As cell_volume: the six edges, their lengths and dot products, the triple product.
    const V3<L> e01 = sub(x[1], x[0]), e02 = sub(x[2], x[0]), e03 = sub(x[3], x[0]);
    const V3<L> e12 = sub(e02, e01), e13 = sub(e03, e01), e23 = sub(e03, e02);
    const V l01 = L::sqrt(dot(e01, e01)), l02 = L::sqrt(dot(e02, e02)),
            l03 = L::sqrt(dot(e03, e03)), l12 = L::sqrt(dot(e12, e12)),
            l13 = L::sqrt(dot(e13, e13)), l23 = L::sqrt(dot(e23, e23));
    const V six_v = dot(e01, cross(e02, e03));
    const V triple = L::abs(six_v);
    const V region = triple / six;
    const V d01_02 = dot(e01, e02), d01_03 = dot(e01, e03), d02_03 = dot(e02, e03);
    const V d01_12 = dot(e01, e12), d01_13 = dot(e01, e13), d12_13 = dot(e12, e13);
    const V d02_12 = dot(e02, e12), d02_23 = dot(e02, e23), d12_23 = dot(e12, e23);
    const V d03_13 = dot(e03, e13), d03_23 = dot(e03, e23), d13_23 = dot(e13, e23);
    const V denom[4] = {l01 * l02 * l03 + d01_02 * l03 + d01_03 * l02 + d02_03 * l01,
                        l01 * l12 * l13 - d01_12 * l13 - d01_13 * l12 + d12_13 * l01,
                        l02 * l12 * l23 + d02_12 * l23 - d02_23 * l12 - d12_23 * l02,
                        l03 * l13 * l23 + d03_13 * l23 + d03_23 * l13 + d13_23 * l03};
    V solid = L::zero();
    for (int k = 0; k < 4; ++k) {
      const V r = L::load(b.r[k] + l);
      solid = solid + r * r * r * two * upper_atan2<L>(triple, denom[k]) / three;
    }
    // std::max(region - solid, fraction * region): the second when the first is less.
    const V left = region - solid, right = fraction * region;
    L::store(b.fluid + l, L::select(L::less(left, right), right, left));
    L::store(b.signed_region + l, six_v / six);
  }
}

} // namespace gouge::pfv::cell_volume_kernel
