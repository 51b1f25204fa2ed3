// Linear elastic contact with a Coulomb slider (Cundall & Strack 1979), in
// YADE's conventions (docs/design.md §2.1): F_n = k_n δ, k_n = 2 E r1 r2 / (r1 + r2),
// k_s = ratio · k_n, incremental shear force rotated with the contact frame,
// |F_t| <= F_n tan φ. Pure functions of one contact, the scalar instantiation of the
// law's parts (contact/normal_linear.hpp, contact/tangential_coulomb.hpp), which the batch
// kernels of the engine (contact/) run on several lanes; no I/O.
#pragma once

#include "config/keys.hpp"
#include "contact/contact_law.hpp"
#include "contact/contact_parts.hpp"
#include "core/scene.hpp"
#include "core/vec.hpp"

#include <cmath>
#include <string>

namespace gouge {

/// The law's parameters; [material] in a scene config (the compaction stage replaces φ
/// by [compact] compaction_friction_angle_rad).
struct ContactLawParams {
  double contact_modulus = 1e9;
  double stiffness_ratio = 0.25;
  double friction_angle_rad = 0.5236;
  /// The law's parts, by name in contact/contact_parts.hpp's table.
  std::string normal = "linear";
  std::string tangential = "coulomb";
  std::string rolling = "none";
  double rolling_stiffness_factor = 1.0;     ///< α_r in k_r = α_r k_s r_i r_j
  double rolling_friction_coefficient = 0.1; ///< η_r in |M_r| ≤ η_r min(r_i, r_j) F_n
  double tan_friction() const { return std::tan(friction_angle_rad); }
};

inline void declare_keys(Keys& k, ContactLawParams& p) {
  k.number("contact_modulus", p.contact_modulus, "Pa", Range::positive(),
           "E in k_n = 2 E r1 r2 / (r1 + r2) (a plate: k_n = E r); the SI's k_n/D_p");
  k.number("stiffness_ratio", p.stiffness_ratio, "–", Range::non_negative(), "k_s / k_n");
  k.number("friction_angle_rad", p.friction_angle_rad, "rad", {0, M_PI / 2, false, true},
           "φ of the Coulomb cap |F_t| ≤ F_n tan φ in shear and injection; the SI's "
           "\"μ_p = 0.52\" is this angle (30°)");
  using contact_parts::Role, contact_parts::part_names;
  k.word("normal", p.normal, part_names(Role::normal), "the normal part of the contact law");
  k.word("tangential", p.tangential, part_names(Role::tangential),
         "the tangential part of the contact law");
  k.word("rolling", p.rolling, part_names(Role::rolling),
         "the rolling resistance part: \"none\" (no moment, no cost) or \"elastic_plastic\" "
         "(YADE's CohFrictPhys moment law)");
  k.number("rolling_stiffness_factor", p.rolling_stiffness_factor, "–", Range::non_negative(),
           "α_r in the rolling stiffness k_r = α_r k_s r_i r_j (YADE's alphaKr); rolling = "
           "\"elastic_plastic\" only");
  k.number("rolling_friction_coefficient", p.rolling_friction_coefficient, "–",
           Range::non_negative(),
           "η_r in the rolling cap |M_r| ≤ η_r min(r_i, r_j) F_n (YADE's etaRoll); rolling = "
           "\"elastic_plastic\" only");
}

/// Normal stiffness of two spheres (N/m). A plate acts as a sphere of the same radius
/// (YADE's Ip2_FrictMat_FrictMat_FrictPhys for walls), so k_n = E r.
inline double normal_stiffness(double E, double r1, double r2) {
  return contact_parts::LinearNormal::stiffness<simd::Scalar>(2 * E, r1, r2);
}

/// Kinematics of one contact at this step, relative to side i.
struct ContactKinematics {
  Vec3 normal;            ///< unit, i → j
  double overlap;         ///< m, δ > 0
  Vec3 relative_velocity; ///< m/s, velocity of j's contact point minus i's
  Vec3 spin_sum;          ///< rad/s, ω_i + ω_j (for the twist of the frame)
};

/// Forces of one contact on j (a plate for plate contacts).
struct ContactResult {
  Vec3 force = Vec3::Zero();      ///< N, total force on j; i receives −force
  Vec3 moment_dir = Vec3::Zero(); ///< n × F_t; torque on a body is −(its lever arm) · this
  bool sliding = false;
};

/// Updates the contact's stored state (normal, normal_force, shear_force) and returns the
/// forces. k_n is the pair's normal stiffness; tan_phi the friction. The law's parts
/// (contact/contact_law.hpp) on one lane: the batch kernels run the same parts on two,
/// four or eight, so every path gives these bits.
[[gnu::always_inline]] inline ContactResult update_contact(Contact& c, const ContactKinematics& k,
                                                           double k_n, double stiffness_ratio,
                                                           double tan_phi, double dt) {
  using L = simd::Scalar;
  using W = simd::V3<L>;
  const auto lanes = [](const Vec3& v) { return W{v.x(), v.y(), v.z()}; };
  const auto vec = [](const W& v) { return Vec3(v.x, v.y, v.z); };
  const contact_parts::LawInput<L> in{lanes(k.normal),
                                      k.overlap,
                                      lanes(k.relative_velocity),
                                      lanes(k.spin_sum),
                                      lanes(c.normal),
                                      lanes(c.shear_force),
                                      k_n};
  const contact_parts::LawOutput<L> out =
      contact_parts::linear_coulomb_law<L>(in, stiffness_ratio, tan_phi, dt);
  c.normal = k.normal;
  c.normal_force = out.fn;
  c.shear_force = vec(out.shear);
  ContactResult r;
  r.force = vec(out.force);
  r.moment_dir = vec(out.moment_dir);
  r.sliding = out.sliding;
  return r;
}

/// A contact is sliding when |F_t| reaches F_n tan φ, to round-off.
inline bool is_sliding(const Contact& c, double tan_phi) {
  return c.touching() && c.shear_force.norm() >= c.normal_force * tan_phi * (1 - 1e-9);
}

} // namespace gouge
