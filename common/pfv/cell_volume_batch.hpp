// cell_volume (pore_geometry.hpp) for interior cells (four spheres, no plate vertex),
// several cells per instruction: eight with AVX-512, four with AVX2 when the processor has
// them, two with SSE2 (core/simd.hpp). Every lane performs the scalar operations of cell_volume and
// upper_atan2 in the same order (selects instead of branches, no fused multiply-add), so
// the volumes are bit-identical to the one-cell path whatever the instruction set, and the
// once-per-step update of every cell's volume costs a fraction of the scalar loop's.
#pragma once

#include "core/simd.hpp"

namespace gouge::pfv {

/// A group of interior cells: vertex k of lane l at (x, y, z)[k][l] (its image position)
/// with radius r[k][l]; outputs per lane.
struct CellVolumeBatch {
  static constexpr int capacity = 8;
  alignas(64) double x[4][capacity], y[4][capacity], z[4][capacity]; ///< m
  alignas(64) double r[4][capacity];                                 ///< m
  alignas(64) double fluid[capacity];                                ///< m³, CellVolume::fluid
  alignas(64) double signed_region[capacity]; ///< m³, CellVolume::signed_region
};

/// CellVolume::fluid and signed_region of every lane (all capacity lanes are used).
void interior_cell_volumes(CellVolumeBatch& b, double min_fluid_fraction);
/// The same with a chosen instruction set (avx2 or avx512 only where simd::best_lanes()
/// says so).
void interior_cell_volumes(simd::Lanes lanes, CellVolumeBatch& b, double min_fluid_fraction);

} // namespace gouge::pfv
