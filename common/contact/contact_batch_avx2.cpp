// The AVX2 path of update_contact_batch. This file is compiled with -mavx2 (and without
// fused multiply-add, see common/CMakeLists.txt); it is only called when
// simd::best_lanes() found AVX2 on the processor.
#include "contact/contact_batch.hpp"
#include "contact/contact_batch_kernel.hpp"
#include "core/simd_lanes.hpp"

namespace gouge {

void update_contact_batch_avx2(ContactBatch& b, double stiffness_ratio, double tan_phi, double dt) {
  contact_batch_kernel::update<simd::Avx2>(b, stiffness_ratio, tan_phi, dt);
}

} // namespace gouge
