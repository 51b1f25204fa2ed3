// The AVX2 path of update_contact_batch. This file alone is compiled with -mavx2 (and
// without fused multiply-add, see common/CMakeLists.txt); it is only called when
// best_contact_lanes() found AVX2 on the processor.
#include "dem/contact_batch.hpp"
#include "dem/contact_batch_kernel.hpp"

#include <immintrin.h>

namespace gouge {

namespace {
struct Avx2Lanes {
  using V = __m256d;
  static constexpr int width = 4;
  static V load(const double* p) { return _mm256_load_pd(p); }
  static void store(double* p, V v) { _mm256_store_pd(p, v); }
  static V splat(double a) { return _mm256_set1_pd(a); }
  static V zero() { return _mm256_setzero_pd(); }
  static V sqrt(V a) { return _mm256_sqrt_pd(a); }
  static V greater(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_GT_OQ); }
  static V not_equal(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_NEQ_UQ); }
  static V both(V a, V b) { return _mm256_and_pd(a, b); }
  /// mask ? a : b, lane by lane (mask all ones or all zeros).
  static V select(V mask, V a, V b) {
    return _mm256_or_pd(_mm256_and_pd(mask, a), _mm256_andnot_pd(mask, b));
  }
};
} // namespace

void update_contact_batch_avx2(ContactBatch& b, double stiffness_ratio, double tan_phi, double dt) {
  contact_batch_kernel::update<Avx2Lanes>(b, stiffness_ratio, tan_phi, dt);
}

} // namespace gouge
