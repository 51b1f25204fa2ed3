// The direct path of the contacts effect: candidate pairs of the list taken four
// consecutive ones at a time and tested for touch from their spheres alone (centres and
// radii read with whole-vector loads and a 4 × 4 transpose); the touching ones, about 70%,
// gathered into the batch of contact_batch_kernel.hpp four at a time, their records and
// bodies read the same way (no pair-by-pair staging), and their records written back the
// same way. A pair that does not touch skips the law: it holds zeros already, or is
// cleared when it touched at the last step (the batched path's rule), and the +0 it would
// add to its particles' sums would change none of their bits (a sum formed from +0 never
// is −0, and x + (+0) = x for every other x). So the records and the sums are bit for bit
// those of the batched path, which stays the path of plate contacts, of the list's tail
// and of processors without AVX2. The effect's two passes over the particles, the bodies'
// copy before the law and the sums after it, go four particles at a time here too.
#pragma once

#include "core/scene.hpp"

#include <cstdint>

namespace gouge {

/// Per particle, what the law reads of it, copied once per step: a partner's data in two
/// adjacent cache lines instead of four scattered arrays. Ten doubles in this order (the
/// direct path loads them as 4 + 4 + 2).
struct ContactBody {
  double x, y, z, radius; ///< m
  double vx, vy, vz;      ///< m/s
  double wx, wy, wz;      ///< rad/s
  Vec3 velocity() const { return {vx, vy, vz}; }
  Vec3 spin() const { return {wx, wy, wz}; }
};
static_assert(sizeof(ContactBody) == 10 * sizeof(double));

/// A force and a torque on one body.
struct ForceTorque {
  Vec3 force = Vec3::Zero();  ///< N
  Vec3 torque = Vec3::Zero(); ///< N m (zero for a plate)
};

/// What the direct path reads and writes (the contacts effect's own arrays).
struct DirectContactArgs {
  Contact* contacts;            ///< the list, sorted by (i, j)
  const ContactBody* bodies;    ///< per particle
  double contact_modulus;       ///< Pa: k_n = 2 E r_i r_j / (r_i + r_j), normal_stiffness
  ForceTorque* reactions;       ///< per particle i: −F and −arm_i n × F_t, summed
  ForceTorque* actions;         ///< per particle j not deferred: F and the torque, summed
  ForceTorque* results;         ///< per candidate, for a deferred j (and 0 when lost)
  const std::uint8_t* deferred; ///< per particle
  double cell_x, cell_z;        ///< m, periodic lengths
  double inverse_x, inverse_z;  ///< 1/m
  double stiffness_ratio, tan_phi, dt;
};

/// What the bodies' copy reads and writes: per particle its ContactBody, and when
/// `reference` is set its squared displacement since the list's build
/// (NeighbourSearch::displacement2).
struct BodyCopyArgs {
  const Vec3* position;
  const Vec3* velocity;
  const Vec3* spin;
  const double* radius;
  const Vec3* reference; ///< positions at the list's build, or null for no check
  ContactBody* bodies;
  double cell_x, cell_z;       ///< m, periodic lengths
  double inverse_x, inverse_z; ///< 1/m
};

/// The bodies' copy of particles p, p + 1, … four at a time while four remain before end
/// and one more after them before count (a group reads one double past its last
/// particle's vectors); the two largest squared displacements seen join first ≥ second
/// (NeighbourSearch::keep_two_largest). Returns the first particle left for the caller.
/// Only call it where simd::supports(simd::Lanes::avx2).
std::ptrdiff_t copy_bodies_avx2(const BodyCopyArgs& a, std::ptrdiff_t p, std::ptrdiff_t end,
                                std::ptrdiff_t count, double& first, double& second);

/// What pass 2 reads and writes for the particles it takes four at a time.
struct ParticleSumArgs {
  Vec3* force;                  ///< N, per particle
  Vec3* torque;                 ///< N m, per particle
  ForceTorque* reactions;       ///< per particle, pass 1's sums on it as i (zeroed)
  ForceTorque* actions;         ///< per particle, pass 1's sums on it as j (zeroed)
  const std::uint8_t* deferred; ///< per particle: its actions are in the results instead
  bool set;                     ///< the forces and torques are set, not added to
};

/// Pass 2 for particles p, p + 1, … four at a time while four remain before end and none
/// of them is deferred: force += reaction's force, then += action's force (the torque
/// alike), component by component as Vec3's += (with `set`, force = reaction's force +
/// action's force: ContactEngine::forces with set); the reactions and actions read are left
/// zero, for the next step's pass 1. Returns the first particle left for the
/// caller (a deferred one among the next four, or the tail). Only call it where
/// simd::supports(simd::Lanes::avx2).
std::ptrdiff_t sum_particles_avx2(const ParticleSumArgs& a, std::ptrdiff_t p, std::ptrdiff_t end);

/// The law on candidates k, k + 1, … four at a time, in list order, while four remain
/// before k_end and none of the four is a plate contact; returns the first candidate left
/// (the caller takes it, and the next three, through the batched path). Only call it where
/// simd::supports(simd::Lanes::avx2).
std::int32_t law_direct_avx2(const DirectContactArgs& a, std::int32_t k, std::int32_t k_end);

} // namespace gouge
