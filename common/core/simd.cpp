#include "core/simd.hpp"

namespace gouge::simd {

Lanes best_lanes() {
  static const Lanes best = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") ? Lanes::avx2 : Lanes::sse2;
  }();
  return best;
}

} // namespace gouge::simd
