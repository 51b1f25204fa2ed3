// The AVX-512 path of interior_cell_volumes. This file is compiled with -mavx512f
// -mavx512dq (and without fused multiply-add, see common/CMakeLists.txt); it is only
// called when simd::best_lanes() found AVX-512 F and DQ on the processor.
#include "core/simd_lanes.hpp"
#include "pfv/cell_volume_batch.hpp"
#include "pfv/cell_volume_batch_kernel.hpp"

namespace gouge::pfv {

void interior_cell_volumes_avx512(CellVolumeBatch& b, double min_fluid_fraction) {
  cell_volume_kernel::volumes<simd::Avx512>(b, min_fluid_fraction);
}

} // namespace gouge::pfv
