// Linear elastic contact with a Coulomb slider (Cundall & Strack 1979), in
// YADE's conventions (docs/design.md §2.1): F_n = k_n δ, k_n = 2 E r1 r2 / (r1 + r2),
// k_s = ratio · k_n, incremental shear force rotated with the contact frame,
// |F_t| <= F_n tan φ. Pure functions of one contact (the same law on a batch of
// particle contacts is in contact_batch.hpp); no I/O.
#pragma once

#include "config/keys.hpp"
#include "core/scene.hpp"
#include "core/vec.hpp"

#include <cmath>

namespace gouge {

/// The law's parameters; [material] in a scene config (the compaction stage replaces φ
/// by [compact] compaction_friction_angle_rad).
struct ContactLawParams {
  double contact_modulus = 1e9;
  double stiffness_ratio = 0.25;
  double friction_angle_rad = 0.5236;
  double tan_friction() const { return std::tan(friction_angle_rad); }
};

inline void declare_keys(Keys& k, ContactLawParams& p) {
  k.number("contact_modulus", p.contact_modulus, "Pa", Range::positive(),
           "E in k_n = 2 E r1 r2 / (r1 + r2) (a plate: k_n = E r); the SI's k_n/D_p");
  k.number("stiffness_ratio", p.stiffness_ratio, "–", Range::non_negative(), "k_s / k_n");
  k.number("friction_angle_rad", p.friction_angle_rad, "rad", {0, M_PI / 2, false, true},
           "φ of the Coulomb cap |F_t| ≤ F_n tan φ in shear and injection; the SI's "
           "\"μ_p = 0.52\" is this angle (30°)");
}

/// Normal stiffness of two spheres (N/m). A plate acts as a sphere of the same radius
/// (YADE's Ip2_FrictMat_FrictMat_FrictPhys for walls), so k_n = E r.
inline double normal_stiffness(double E, double r1, double r2) {
  return 2 * E * r1 * r2 / (r1 + r2);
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

/// Rotates the stored shear force with the contact frame (normal change, then the mean
/// spin about the normal), keeping its magnitude: a rigid rotation of the pair leaves |F_t|
/// unchanged (objectivity). First-order rotation as in YADE's ScGeom::rotate, then
/// projection onto the new tangent plane and restoration of the norm.
[[gnu::always_inline]] inline Vec3 rotate_shear_force(const Vec3& shear, const Vec3& old_normal,
                                                      const Vec3& normal, const Vec3& spin_sum,
                                                      double dt) {
  const double before2 = shear.squaredNorm();
  if (before2 == 0) return Vec3::Zero();
  Vec3 s = shear - shear.cross(old_normal.cross(normal));
  s -= s.cross((0.5 * dt * normal.dot(spin_sum)) * normal);
  s -= s.dot(normal) * normal;
  const double after2 = s.squaredNorm();
  return after2 > 0 ? Vec3(s * std::sqrt(before2 / after2)) : Vec3::Zero();
}

/// Updates the contact's stored state (normal, normal_force, shear_force) and
/// returns the forces. k_n is the pair's normal stiffness; tan_phi the friction.
[[gnu::always_inline]] inline ContactResult update_contact(Contact& c, const ContactKinematics& k,
                                                           double k_n, double stiffness_ratio,
                                                           double tan_phi, double dt) {
  // A pair that did not touch holds a zero shear force, which the rotation keeps zero.
  Vec3 shear = rotate_shear_force(c.shear_force, c.normal, k.normal, k.spin_sum, dt);
  const Vec3 vt = k.relative_velocity - k.relative_velocity.dot(k.normal) * k.normal;
  shear -= (stiffness_ratio * k_n * dt) * vt;
  const double fn = k_n * k.overlap;
  const double cap = fn * tan_phi;
  const double s2 = shear.squaredNorm();
  ContactResult r;
  if (s2 > cap * cap) {
    shear *= cap / std::sqrt(s2);
    r.sliding = true;
  }
  c.normal = k.normal;
  c.normal_force = fn;
  c.shear_force = shear;
  r.force = fn * k.normal + shear;
  r.moment_dir = k.normal.cross(shear);
  return r;
}

/// A contact is sliding when |F_t| reaches F_n tan φ, to round-off.
inline bool is_sliding(const Contact& c, double tan_phi) {
  return c.touching() && c.shear_force.norm() >= c.normal_force * tan_phi * (1 - 1e-9);
}

} // namespace gouge
