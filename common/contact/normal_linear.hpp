// The normal part of the contact law: linear elastic, F_n = k_n δ with
// k_n = 2 E r_i r_j / (r_i + r_j) (YADE's Ip2_FrictMat_FrictMat_FrictPhys; a plate acts as
// a sphere of the same radius, k_n = E r). Stateless, written once over lanes
// (core/lane_math.hpp): every path of the engine, and the scalar reference, use it.
#pragma once

#include "core/lane_math.hpp"

namespace gouge::contact_parts {

struct LinearNormal {
  /// N/m, from 2 E (two_modulus, Pa) and the radii (m), in normal_stiffness's order.
  template <class L>
  [[gnu::always_inline]] static typename L::V stiffness(typename L::V two_modulus, typename L::V ri,
                                                        typename L::V rj) {
    return ((two_modulus * ri) * rj) / (ri + rj);
  }
  /// N, from k_n (N/m) and the overlap δ > 0 (m).
  template <class L>
  [[gnu::always_inline]] static typename L::V force(typename L::V kn, typename L::V overlap) {
    return kn * overlap;
  }
};

} // namespace gouge::contact_parts
