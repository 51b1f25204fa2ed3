#include "contact/contact_batch.hpp"
#include "contact/contact_batch_kernel.hpp"
#include "core/simd_lanes.hpp"

namespace gouge {

void update_contact_batch_avx2(ContactBatch& b, double stiffness_ratio, double tan_phi,
                               double dt); // contact_batch_avx2.cpp
void update_contact_batch_avx512(ContactBatch& b, double stiffness_ratio, double tan_phi,
                                 double dt); // contact_batch_avx512.cpp

void update_contact_batch(ContactLanes lanes, ContactBatch& b, double stiffness_ratio,
                          double tan_phi, double dt) {
  if (lanes == ContactLanes::avx512)
    update_contact_batch_avx512(b, stiffness_ratio, tan_phi, dt);
  else if (lanes == ContactLanes::avx2)
    update_contact_batch_avx2(b, stiffness_ratio, tan_phi, dt);
  else
    contact_batch_kernel::update<simd::Sse2>(b, stiffness_ratio, tan_phi, dt);
}

void update_contact_batch(ContactBatch& b, double stiffness_ratio, double tan_phi, double dt) {
  update_contact_batch(simd::best_lanes(), b, stiffness_ratio, tan_phi, dt);
}

} // namespace gouge
