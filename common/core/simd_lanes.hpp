// Lane types for kernels written once for several instruction sets (contact batch, cell
// volumes): SSE2 (2 doubles) everywhere, AVX2 (4 doubles) in the files compiled with
// -mavx2 and AVX-512 (8 doubles) in those compiled with -mavx512f -mavx512dq (see
// common/CMakeLists.txt), chosen at run time by best_lanes(). The types are in an
// anonymous namespace on purpose: each file that instantiates a kernel with them gets its
// own copy, so a wider instantiation can never be merged at link time into a caller on a
// narrower path. No fused multiply-add anywhere: every lane rounds as
// the scalar code does. The scalar lane type and the vector arithmetic over lanes are in
// core/lane_math.hpp.
#pragma once

#include "core/lane_math.hpp"
#include "core/simd.hpp"

#include <immintrin.h>

namespace gouge::simd {

namespace {

struct Sse2 {
  using V = __m128d;
  using M = V; ///< a mask: all ones or all zeros per lane
  static constexpr int width = 2;
  static V load(const double* p) { return _mm_load_pd(p); }
  static void store(double* p, V v) { _mm_store_pd(p, v); }
  static V splat(double a) { return _mm_set1_pd(a); }
  static V zero() { return _mm_setzero_pd(); }
  static V sqrt(V a) { return _mm_sqrt_pd(a); }
  static V abs(V a) { return _mm_andnot_pd(_mm_set1_pd(-0.0), a); }
  static V greater(V a, V b) { return _mm_cmpgt_pd(a, b); }
  static V less(V a, V b) { return _mm_cmplt_pd(a, b); }
  static V equal(V a, V b) { return _mm_cmpeq_pd(a, b); }
  static V not_equal(V a, V b) { return _mm_cmpneq_pd(a, b); }
  static V both(V a, V b) { return _mm_and_pd(a, b); }
  /// True when some lane of mask is set.
  static bool any(V mask) { return _mm_movemask_pd(mask) != 0; }
  static V negate(V mask) { return _mm_xor_pd(mask, _mm_castsi128_pd(_mm_set1_epi32(-1))); }
  /// mask ? a : b, lane by lane (mask all ones or all zeros).
  static V select(V mask, V a, V b) {
    return _mm_or_pd(_mm_and_pd(mask, a), _mm_andnot_pd(mask, b));
  }
};

#if defined(__AVX2__)
struct Avx2 {
  using V = __m256d;
  using M = V; ///< a mask: all ones or all zeros per lane
  static constexpr int width = 4;
  static V load(const double* p) { return _mm256_load_pd(p); }
  static void store(double* p, V v) { _mm256_store_pd(p, v); }
  static V splat(double a) { return _mm256_set1_pd(a); }
  static V zero() { return _mm256_setzero_pd(); }
  static V sqrt(V a) { return _mm256_sqrt_pd(a); }
  static V abs(V a) { return _mm256_andnot_pd(_mm256_set1_pd(-0.0), a); }
  static V greater(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_GT_OS); }
  static V less(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_LT_OS); }
  static V equal(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_EQ_OQ); }
  static V not_equal(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_NEQ_UQ); }
  static V both(V a, V b) { return _mm256_and_pd(a, b); }
  /// True when some lane of mask is set.
  static bool any(V mask) { return _mm256_movemask_pd(mask) != 0; }
  static V negate(V mask) {
    return _mm256_xor_pd(mask, _mm256_castsi256_pd(_mm256_set1_epi32(-1)));
  }
  /// mask ? a : b, lane by lane (mask all ones or all zeros).
  static V select(V mask, V a, V b) {
    return _mm256_or_pd(_mm256_and_pd(mask, a), _mm256_andnot_pd(mask, b));
  }
  /// Rows a, b, c, d (four doubles each) to columns: r0 = (a0, b0, c0, d0), … Its own
  /// inverse. For records of four doubles loaded whole (contacts, bodies, quaternions).
  static void transpose(V a, V b, V c, V d, V& r0, V& r1, V& r2, V& r3) {
    const V t0 = _mm256_unpacklo_pd(a, b); // a0 b0 a2 b2
    const V t1 = _mm256_unpackhi_pd(a, b); // a1 b1 a3 b3
    const V t2 = _mm256_unpacklo_pd(c, d); // c0 d0 c2 d2
    const V t3 = _mm256_unpackhi_pd(c, d); // c1 d1 c3 d3
    r0 = _mm256_permute2f128_pd(t0, t2, 0x20);
    r1 = _mm256_permute2f128_pd(t1, t3, 0x20);
    r2 = _mm256_permute2f128_pd(t0, t2, 0x31);
    r3 = _mm256_permute2f128_pd(t1, t3, 0x31);
  }
};
#endif

#if defined(__AVX512F__) && defined(__AVX512DQ__)
/// Eight doubles. Comparisons give all-ones or all-zeros lanes, as on the other two
/// paths, so the kernels select and combine masks the same way; loads and stores are
/// unaligned (a batch's arrays are aligned for AVX2 only).
struct Avx512 {
  using V = __m512d;
  using M = V; ///< a mask: all ones or all zeros per lane
  static constexpr int width = 8;
  static V load(const double* p) { return _mm512_loadu_pd(p); }
  static void store(double* p, V v) { _mm512_storeu_pd(p, v); }
  static V splat(double a) { return _mm512_set1_pd(a); }
  static V zero() { return _mm512_setzero_pd(); }
  // All lanes masked in with a defined pass-through: _mm512_sqrt_pd's undefined one makes
  // GCC 12 warn.
  static V sqrt(V a) { return _mm512_mask_sqrt_pd(a, static_cast<__mmask8>(0xFF), a); }
  static V abs(V a) { return _mm512_andnot_pd(_mm512_set1_pd(-0.0), a); }
  static V mask(__mmask8 k) { return _mm512_castsi512_pd(_mm512_movm_epi64(k)); }
  static V greater(V a, V b) { return mask(_mm512_cmp_pd_mask(a, b, _CMP_GT_OS)); }
  static V less(V a, V b) { return mask(_mm512_cmp_pd_mask(a, b, _CMP_LT_OS)); }
  static V equal(V a, V b) { return mask(_mm512_cmp_pd_mask(a, b, _CMP_EQ_OQ)); }
  static V not_equal(V a, V b) { return mask(_mm512_cmp_pd_mask(a, b, _CMP_NEQ_UQ)); }
  static V both(V a, V b) { return _mm512_and_pd(a, b); }
  /// True when some lane of mask is set.
  static bool any(V mask) { return _mm512_movepi64_mask(_mm512_castpd_si512(mask)) != 0; }
  static V negate(V mask) {
    return _mm512_xor_pd(mask, _mm512_castsi512_pd(_mm512_set1_epi32(-1)));
  }
  /// mask ? a : b, lane by lane (mask all ones or all zeros).
  static V select(V mask, V a, V b) {
    return _mm512_or_pd(_mm512_and_pd(mask, a), _mm512_andnot_pd(mask, b));
  }
};
#endif

} // namespace

} // namespace gouge::simd
