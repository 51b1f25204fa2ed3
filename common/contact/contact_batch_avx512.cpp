// The AVX-512 path of update_contact_batch. This file is compiled with -mavx512f
// -mavx512dq (and without fused multiply-add, see common/CMakeLists.txt); it is only
// called when simd::best_lanes() found AVX-512 F and DQ on the processor.
#include "contact/contact_batch.hpp"
#include "contact/contact_batch_kernel.hpp"
#include "core/simd_lanes.hpp"

namespace gouge {

void update_contact_batch_avx512(ContactBatch& b, double stiffness_ratio, double tan_phi,
                                 double dt) {
  contact_batch_kernel::update<simd::Avx512>(b, stiffness_ratio, tan_phi, dt);
}

} // namespace gouge
