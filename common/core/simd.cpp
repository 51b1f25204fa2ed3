#include "core/simd.hpp"

#include <initializer_list>

namespace gouge::simd {

bool supports(Lanes lanes) {
  __builtin_cpu_init();
  switch (lanes) {
  case Lanes::sse2:
    return true;
  case Lanes::avx2:
    return __builtin_cpu_supports("avx2");
  case Lanes::avx512:
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
  }
  return false;
}

Lanes best_lanes() {
  static const Lanes best = [] {
    for (Lanes l : {Lanes::avx512, Lanes::avx2})
      if (supports(l)) return l;
    return Lanes::sse2;
  }();
  return best;
}

} // namespace gouge::simd
