// The contact law of one group of lanes composed from its parts (normal_linear.hpp,
// tangential_coulomb.hpp), in one pass: instantiated with simd::Scalar it is the readable
// reference, update_contact (dem/linear_coulomb_contact.hpp). The batch kernel
// (contact_batch_kernel.hpp) runs the same parts stage by stage over a whole batch.
#pragma once

#include "contact/normal_linear.hpp"
#include "contact/tangential_coulomb.hpp"
#include "core/lane_math.hpp"

namespace gouge::contact_parts {

/// The kinematics and stored state of one group of contacts, relative to side i.
template <class L>
struct LawInput {
  simd::V3<L> normal;            ///< unit, i → j
  typename L::V overlap;         ///< m, δ > 0
  simd::V3<L> relative_velocity; ///< m/s, j's contact point minus i's
  simd::V3<L> spin_sum;          ///< rad/s, ω_i + ω_j
  simd::V3<L> old_normal;        ///< the stored normal
  simd::V3<L> old_shear;         ///< N, the stored F_t
  typename L::V kn;              ///< N/m
};

template <class L>
struct LawOutput {
  typename L::V fn;       ///< N
  simd::V3<L> shear;      ///< N, the new F_t
  simd::V3<L> force;      ///< N, on j (i receives −force)
  simd::V3<L> moment_dir; ///< n × F_t
  typename L::M sliding;
};

template <class L>
[[gnu::always_inline]] inline LawOutput<L>
linear_coulomb_law(const LawInput<L>& in, double stiffness_ratio, double tan_phi, double dt) {
  using Tangential = IncrementalCoulombTangential;
  const auto turned =
      Tangential::turn<L>(in.old_shear, in.old_normal, in.normal, in.spin_sum, L::splat(0.5 * dt));
  const auto rescale = Tangential::rescale<L>(turned.before2, turned.after2);
  const auto vt = Tangential::tangential_velocity<L>(in.relative_velocity, in.normal);
  LawOutput<L> out;
  out.fn = LinearNormal::force<L>(in.kn, in.overlap);
  const auto step = Tangential::step<L>(turned, rescale, in.kn, vt, L::splat(stiffness_ratio),
                                        L::splat(dt), out.fn, L::splat(tan_phi));
  out.shear = step.shear;
  out.sliding = step.slides;
  out.force = simd::add(simd::scale(out.fn, in.normal), out.shear);
  out.moment_dir = simd::cross(in.normal, out.shear);
  return out;
}

} // namespace gouge::contact_parts
