// Which instruction set the run-time-dispatched kernels use (core/simd_lanes.hpp).
#pragma once

namespace gouge::simd {

enum class Lanes { sse2, avx2, avx512 };

/// AVX-512 (F and DQ) when this processor has it, else AVX2 when it has that, else SSE2
/// (asked once).
Lanes best_lanes();

/// Whether this processor can run the kernels' path for `lanes`.
bool supports(Lanes lanes);

} // namespace gouge::simd
