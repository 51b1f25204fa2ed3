// Terzaghi's one-dimensional consolidation: a layer of thickness H drained at
// one face, impervious at the other, under a step load at t = 0, from a uniform
// excess pore pressure p0.
#pragma once

#include <cmath>
#include <numbers>

namespace gouge::testing {

/// Degree of consolidation U(T) = 1 - p_mean(t) / p0 = 1 - sum_m (2 / M_m^2) exp(-M_m^2 T),
/// M_m = pi (2m + 1) / 2, T = c_v t / H^2.
inline double terzaghi_degree_of_consolidation(double time_factor) {
  double s = 0;
  for (int m = 0; m < 400; ++m) {
    const double big_m = std::numbers::pi * (2 * m + 1) / 2;
    s += 2 / (big_m * big_m) * std::exp(-big_m * big_m * time_factor);
  }
  return 1 - s;
}

} // namespace gouge::testing
