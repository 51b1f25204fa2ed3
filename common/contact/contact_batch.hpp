// The linear Coulomb law of linear_coulomb_contact.hpp on a batch of particle-particle
// contacts in structure-of-arrays form, several contacts per instruction: two with SSE2,
// four with AVX2 and eight with AVX-512 when the processor has them (chosen once, at run
// time). Independent contacts side by side let the long sqrt → div → rotation → sqrt →
// div chain of one contact overlap with its neighbours'. Every lane performs exactly the
// scalar operations of update_contact in the same order (selects instead of branches, no
// fused multiply-add), so every path gives results bit-identical to the one-contact law.
#pragma once

#include "core/simd.hpp"

namespace gouge {

/// Inputs and outputs of update_contact_batch, lane by lane: the kinematics of the contact
/// effect (normal from the branch vector, lever arms r − δ/2).
struct ContactBatch {
  static constexpr int capacity = 32;  ///< lanes; a multiple of kLaneGroup
  static constexpr int kLaneGroup = 8; ///< the batch size is padded to a multiple of this
  int size = 0;
  // Inputs, per lane.
  alignas(32) double dx[capacity], dy[capacity], dz[capacity];    ///< m, branch vector i → j
  alignas(32) double dist2[capacity];                             ///< m², |d|²
  alignas(32) double reach[capacity];                             ///< m, r_i + r_j
  alignas(32) double ri[capacity], rj[capacity];                  ///< m
  alignas(32) double kn[capacity];                                ///< N/m
  alignas(32) double dvx[capacity], dvy[capacity], dvz[capacity]; ///< m/s, v_j − v_i
  alignas(32) double wix[capacity], wiy[capacity], wiz[capacity]; ///< rad/s, ω_i
  alignas(32) double wjx[capacity], wjy[capacity], wjz[capacity]; ///< rad/s, ω_j
  alignas(32) double onx[capacity], ony[capacity], onz[capacity]; ///< stored normal
  alignas(32) double osx[capacity], osy[capacity], osz[capacity]; ///< N, stored F_t
  // Outputs, per lane.
  alignas(32) double nx[capacity], ny[capacity], nz[capacity];    ///< new unit normal
  alignas(32) double fn[capacity];                                ///< N, normal force
  alignas(32) double sx[capacity], sy[capacity], sz[capacity];    ///< N, new F_t
  alignas(32) double fx[capacity], fy[capacity], fz[capacity];    ///< N, force on j
  alignas(32) double mix[capacity], miy[capacity], miz[capacity]; ///< arm_i · n × F_t
  alignas(32) double tjx[capacity], tjy[capacity], tjz[capacity]; ///< N m, torque on j
  // Between the kernel's stages, per lane.
  alignas(32) double overlap[capacity];                           ///< m, reach − |d|
  alignas(32) double tux[capacity], tuy[capacity], tuz[capacity]; ///< N, F_t turned, unscaled
  alignas(32) double before2[capacity], after2[capacity];         ///< N², |F_t|² before, after
  alignas(32) double rescale[capacity];                           ///< √(before2 / after2)
  alignas(32) double vtx[capacity], vty[capacity], vtz[capacity]; ///< m/s, tangential velocity

  /// Pads the batch with lanes that touch nothing (zero stored force, unit distance) up to
  /// a multiple of kLaneGroup.
  void pad() {
    for (; size % kLaneGroup; ++size) {
      const int l = size;
      dx[l] = dy[l] = dz[l] = 0;
      dist2[l] = reach[l] = ri[l] = rj[l] = 1;
      kn[l] = 0;
      dvx[l] = dvy[l] = dvz[l] = wix[l] = wiy[l] = wiz[l] = wjx[l] = wjy[l] = wjz[l] = 0;
      onx[l] = ony[l] = onz[l] = osx[l] = osy[l] = osz[l] = 0;
    }
  }
};

/// The instruction set a batch is evaluated with.
using ContactLanes = simd::Lanes;

/// update_contact on every lane of b (inputs → outputs), b.size a multiple of
/// ContactBatch::kLaneGroup; the stored contact state is left to the caller, which writes
/// the outputs back in contact order.
void update_contact_batch(ContactBatch& b, double stiffness_ratio, double tan_phi, double dt);

/// The same with a chosen instruction set (avx2 only where simd::best_lanes() says so).
void update_contact_batch(ContactLanes lanes, ContactBatch& b, double stiffness_ratio,
                          double tan_phi, double dt);

} // namespace gouge
