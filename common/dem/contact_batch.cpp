#include "dem/contact_batch.hpp"
#include "dem/contact_batch_kernel.hpp"

#include <emmintrin.h>

namespace gouge {

void update_contact_batch_avx2(ContactBatch& b, double stiffness_ratio, double tan_phi,
                               double dt); // contact_batch_avx2.cpp

namespace {
struct Sse2Lanes {
  using V = __m128d;
  static constexpr int width = 2;
  static V load(const double* p) { return _mm_load_pd(p); }
  static void store(double* p, V v) { _mm_store_pd(p, v); }
  static V splat(double a) { return _mm_set1_pd(a); }
  static V zero() { return _mm_setzero_pd(); }
  static V sqrt(V a) { return _mm_sqrt_pd(a); }
  static V greater(V a, V b) { return _mm_cmpgt_pd(a, b); }
  static V not_equal(V a, V b) { return _mm_cmpneq_pd(a, b); }
  static V both(V a, V b) { return _mm_and_pd(a, b); }
  /// mask ? a : b, lane by lane (mask all ones or all zeros).
  static V select(V mask, V a, V b) {
    return _mm_or_pd(_mm_and_pd(mask, a), _mm_andnot_pd(mask, b));
  }
};

bool processor_has_avx2() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2");
}
} // namespace

ContactLanes best_contact_lanes() {
  static const ContactLanes best = processor_has_avx2() ? ContactLanes::avx2 : ContactLanes::sse2;
  return best;
}

void update_contact_batch(ContactLanes lanes, ContactBatch& b, double stiffness_ratio,
                          double tan_phi, double dt) {
  if (lanes == ContactLanes::avx2)
    update_contact_batch_avx2(b, stiffness_ratio, tan_phi, dt);
  else
    contact_batch_kernel::update<Sse2Lanes>(b, stiffness_ratio, tan_phi, dt);
}

void update_contact_batch(ContactBatch& b, double stiffness_ratio, double tan_phi, double dt) {
  update_contact_batch(best_contact_lanes(), b, stiffness_ratio, tan_phi, dt);
}

} // namespace gouge
