// Which instruction set the run-time-dispatched kernels use (core/simd_lanes.hpp).
#pragma once

namespace gouge::simd {

enum class Lanes { sse2, avx2 };

/// AVX2 when this processor has it, otherwise SSE2 (asked once).
Lanes best_lanes();

} // namespace gouge::simd
