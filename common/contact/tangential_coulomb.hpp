// The tangential part of the contact law: an incremental elastic shear force rotated with
// the contact frame and capped by Coulomb, |F_t| <= F_n tan φ (Cundall & Strack 1979, in
// YADE's conventions: ScGeom::rotate, then Law2_ScGeom_FrictPhys_CundallStrack). Stateless:
// the shear force it carries lives in the contact record. Written once over lanes
// (core/lane_math.hpp) in three stages, so that the batch kernel can run each stage as its
// own short loop (contact_batch_kernel.hpp) and the scalar reference can chain them
// (contact_law.hpp); both perform the same operations in the same order.
#pragma once

#include "core/lane_math.hpp"

namespace gouge::contact_parts {

struct IncrementalCoulombTangential {
  template <class L>
  struct Turned {
    simd::V3<L> shear;             ///< N, F_t turned to the new frame, not yet rescaled
    typename L::V before2, after2; ///< N², |F_t|² before and after the turn
  };

  /// Stage 1: the stored F_t turned with the frame (the normal's change, then the mean spin
  /// about the normal) and projected onto the new tangent plane, first order as in YADE's
  /// ScGeom::rotate. half_dt is dt / 2.
  template <class L>
  [[gnu::always_inline]] static Turned<L> turn(const simd::V3<L>& old_shear,
                                               const simd::V3<L>& old_normal, const simd::V3<L>& n,
                                               const simd::V3<L>& spin_sum, typename L::V half_dt) {
    using simd::cross, simd::dot, simd::scale, simd::sub;
    simd::V3<L> s = sub(old_shear, cross(old_shear, cross(old_normal, n)));
    s = sub(s, cross(s, scale(half_dt * dot(n, spin_sum), n)));
    s = sub(s, scale(dot(s, n), n));
    return {s, dot(old_shear, old_shear), dot(s, s)};
  }

  /// Stage 2: the factor that restores the turned force's magnitude, so that a rigid
  /// rotation of the pair leaves |F_t| unchanged (objectivity). Not finite when there was
  /// no force (stage 3 then keeps none).
  template <class L>
  [[gnu::always_inline]] static typename L::V rescale(typename L::V before2, typename L::V after2) {
    return L::sqrt(before2 / after2);
  }

  /// The tangential part of a relative velocity (m/s), rv − (rv · n) n.
  template <class L>
  [[gnu::always_inline]] static simd::V3<L> tangential_velocity(const simd::V3<L>& rv,
                                                                const simd::V3<L>& n) {
    return simd::sub(rv, simd::scale(simd::dot(rv, n), n));
  }

  template <class L>
  struct Step {
    simd::V3<L> shear;    ///< N, the new F_t
    typename L::M slides; ///< |F_t| reached the cap
  };

  /// Stage 3: the rescaled turned force (zero where none was held), the elastic increment
  /// −k_s v_t dt with k_s = ratio · k_n, and the Coulomb cap F_n tan φ.
  template <class L>
  [[gnu::always_inline]] static Step<L>
  step(const Turned<L>& t, typename L::V rescale, typename L::V kn, const simd::V3<L>& vt,
       typename L::V ratio, typename L::V dt, typename L::V fn, typename L::V tan_phi) {
    using V = typename L::V;
    const V zero = L::zero();
    const auto keep = L::both(L::not_equal(t.before2, zero), L::greater(t.after2, zero));
    simd::V3<L> shear = {L::select(keep, rescale * t.shear.x, zero),
                         L::select(keep, rescale * t.shear.y, zero),
                         L::select(keep, rescale * t.shear.z, zero)};
    shear = simd::sub(shear, simd::scale((ratio * kn) * dt, vt));
    const V cap = fn * tan_phi;
    // Few contacts slide (about 170 of 28,700 in the paper's steady shear), so the cap's
    // square root and division are skipped where no lane slides: the same bits, as a lane
    // that does not slide is scaled by exactly one.
    const V s2 = simd::dot(shear, shear);
    const auto slides = L::greater(s2, cap * cap);
    if (L::any(slides))
      shear = simd::scale(L::select(slides, cap / L::sqrt(s2), L::splat(1)), shear);
    return {shear, slides};
  }
};

} // namespace gouge::contact_parts
