// The AVX2 path of interior_cell_volumes. This file is compiled with -mavx2 (and without
// fused multiply-add, see common/CMakeLists.txt); it is only called when
// simd::best_lanes() found AVX2 on the processor.
#include "core/simd_lanes.hpp"
#include "pfv/cell_volume_batch.hpp"
#include "pfv/cell_volume_batch_kernel.hpp"

namespace gouge::pfv {

void interior_cell_volumes_avx2(CellVolumeBatch& b, double min_fluid_fraction) {
  cell_volume_kernel::volumes<simd::Avx2>(b, min_fluid_fraction);
}

} // namespace gouge::pfv
