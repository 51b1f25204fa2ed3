#include "pfv/cell_volume_batch.hpp"
#include "core/simd_lanes.hpp"
#include "pfv/cell_volume_batch_kernel.hpp"

namespace gouge::pfv {

void interior_cell_volumes_avx2(CellVolumeBatch& b,
                                double min_fluid_fraction); // cell_volume_batch_avx2.cpp
void interior_cell_volumes_avx512(CellVolumeBatch& b,
                                  double min_fluid_fraction); // cell_volume_batch_avx512.cpp

void interior_cell_volumes(simd::Lanes lanes, CellVolumeBatch& b, double min_fluid_fraction) {
  if (lanes == simd::Lanes::avx512)
    interior_cell_volumes_avx512(b, min_fluid_fraction);
  else if (lanes == simd::Lanes::avx2)
    interior_cell_volumes_avx2(b, min_fluid_fraction);
  else
    cell_volume_kernel::volumes<simd::Sse2>(b, min_fluid_fraction);
}

void interior_cell_volumes(CellVolumeBatch& b, double min_fluid_fraction) {
  interior_cell_volumes(simd::best_lanes(), b, min_fluid_fraction);
}

} // namespace gouge::pfv
