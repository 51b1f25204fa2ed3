// The rolling resistance part "elastic_plastic": an elastic-plastic moment against the
// relative rolling rotation of the pair, after YADE's CohFrictPhys moment law
// (Law2_ScGeom6D_CohFrictPhys_CohesionMoment, incremental form) and MercuryDPM's rolling
// friction (RollingFrictionInteraction):
//   Δθ_r = (ω_j − ω_i)_⊥ dt   (the relative rotation about axes in the tangent plane),
//   M_r ← M_r − (M_r · n) n − k_r Δθ_r,   |M_r| ≤ η_r min(r_i, r_j) F_n,
// with k_r = α_r k_s r_i r_j (YADE's Ip2_CohFrictMat_CohFrictMat_CohFrictPhys: kr =
// alphaKr · ks · Da · Db; its cap maxRollPl = etaRoll · min(Da, Db)). M_r acts on j and
// −M_r on i. The stored moment is projected onto the new tangent plane, as MercuryDPM
// does its rolling spring. Stateless: M_r is kept by the engine beside the contact list.
#pragma once

#include "core/lane_math.hpp"

namespace gouge::contact_parts {

struct ElasticPlasticRolling {
  /// N m/rad: α_r (factor) · k_s · r_i r_j.
  template <class L>
  [[gnu::always_inline]] static typename L::V stiffness(typename L::V factor, typename L::V ks,
                                                        typename L::V ri, typename L::V rj) {
    return ((factor * ks) * ri) * rj;
  }

  template <class L>
  struct Step {
    simd::V3<L> moment;   ///< N m, the new M_r (on j)
    typename L::M slides; ///< |M_r| reached the cap
  };

  /// The new M_r from the stored one, the new unit normal n, ω_j − ω_i (rad/s), k_r, dt
  /// and the cap η_r min(r_i, r_j) F_n (N m).
  template <class L>
  [[gnu::always_inline]] static Step<L> step(const simd::V3<L>& old_moment, const simd::V3<L>& n,
                                             const simd::V3<L>& relative_spin, typename L::V kr,
                                             typename L::V dt, typename L::V cap) {
    using simd::dot, simd::scale, simd::sub;
    using V = typename L::V;
    const simd::V3<L> bend = sub(relative_spin, scale(dot(relative_spin, n), n));
    simd::V3<L> m = sub(old_moment, scale(dot(old_moment, n), n));
    m = sub(m, scale(kr * dt, bend));
    const V m2 = dot(m, m);
    const auto slides = L::greater(m2, cap * cap);
    if (L::any(slides)) m = scale(L::select(slides, cap / L::sqrt(m2), L::splat(1)), m);
    return {m, slides};
  }
};

} // namespace gouge::contact_parts
