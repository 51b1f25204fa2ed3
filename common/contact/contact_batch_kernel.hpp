// The body of update_contact_batch, written once for any lane width: the law's parts
// (normal_linear.hpp, tangential_coulomb.hpp) stage by stage over a batch. Included only by
// contact_batch.cpp (SSE2), contact_batch_avx2.cpp and contact_direct_avx2.cpp (AVX2) and
// contact_batch_avx512.cpp (AVX-512), each with its own lane type declared in an
// anonymous namespace, so the instantiations never merge at link time.
#pragma once

#include "contact/contact_batch.hpp"
#include "contact/normal_linear.hpp"
#include "contact/tangential_coulomb.hpp"
#include "core/simd_lanes.hpp"

namespace gouge::contact_batch_kernel {

using simd::add;
using simd::cross;
using simd::dot;
using simd::scale;
using simd::sub;
using Tangential = contact_parts::IncrementalCoulombTangential;

/// What the law gives one group of lanes (stage 4 of update), in registers.
template <class Lanes>
struct GroupForces {
  using V = typename Lanes::V;
  using W = simd::V3<Lanes>;
  W normal;   ///< new unit normal
  V fn;       ///< N, normal force
  W shear;    ///< N, new F_t
  W force;    ///< N, on j
  W moment_i; ///< arm_i · n × F_t
  W torque_j; ///< N m, on j
};

/// Three of the batch's component arrays from lane l, as one vector triple.
template <class Lanes>
[[gnu::always_inline]] inline simd::V3<Lanes> load3(const double* x, const double* y,
                                                    const double* z, int l) {
  return {Lanes::load(x + l), Lanes::load(y + l), Lanes::load(z + l)};
}

template <class Lanes>
[[gnu::always_inline]] inline void store3(double* x, double* y, double* z, int l,
                                          const simd::V3<Lanes>& v) {
  Lanes::store(x + l, v.x);
  Lanes::store(y + l, v.y);
  Lanes::store(z + l, v.z);
}

/// Stage 1 of update on one group of lanes: the unit normal d / |d| and the overlap
/// r_i + r_j − |d|, stored into the batch from lane l.
template <class Lanes>
[[gnu::always_inline]] inline void
store_normal_and_overlap(ContactBatch& b, int l, const simd::V3<Lanes>& d, typename Lanes::V dist2,
                         typename Lanes::V reach) {
  const typename Lanes::V dist = Lanes::sqrt(dist2);
  Lanes::store(b.overlap + l, reach - dist);
  store3<Lanes>(b.nx, b.ny, b.nz, l, scale(Lanes::splat(1) / dist, d));
}

/// Stages 2 and 3 of update, on the whole batch, after stage 1.
template <class Lanes>
[[gnu::always_inline]] inline void prepare_after_normals(ContactBatch& b, double dt) {
  using V = typename Lanes::V;
  using W = simd::V3<Lanes>;
  const V half = Lanes::splat(0.5);
  const V half_dt = Lanes::splat(0.5 * dt);
  // Four loops over the lanes (the first in prepare, or the caller's; the fourth in
  // update, or the caller's, group by group through forces_of_group), split at the square
  // roots and divisions: each loop's iterations are short and independent, so the
  // processor overlaps one group's long sqrt → div chain with the next groups' (one loop
  // would stall on every chain, its iterations too long for the reorder window). The
  // stages pass their values through the batch, stored and reloaded exactly.
  constexpr int w = Lanes::width;
  // 2. Kinematics, as the engine's staging forms them, and the tangential part's turn.
  for (int l = 0; l < b.size; l += w) {
    const W n = load3<Lanes>(b.nx, b.ny, b.nz, l);
    const V overlap = Lanes::load(b.overlap + l);
    const V arm_i = Lanes::load(b.ri + l) - half * overlap;
    const V arm_j = Lanes::load(b.rj + l) - half * overlap;
    const W wi = load3<Lanes>(b.wix, b.wiy, b.wiz, l), wj = load3<Lanes>(b.wjx, b.wjy, b.wjz, l);
    const W rv = sub(load3<Lanes>(b.dvx, b.dvy, b.dvz, l),
                     cross(add(scale(arm_j, wj), scale(arm_i, wi)), n));
    const auto turned =
        Tangential::turn<Lanes>(load3<Lanes>(b.osx, b.osy, b.osz, l),
                                load3<Lanes>(b.onx, b.ony, b.onz, l), n, add(wi, wj), half_dt);
    Lanes::store(b.before2 + l, turned.before2);
    Lanes::store(b.after2 + l, turned.after2);
    store3<Lanes>(b.tux, b.tuy, b.tuz, l, turned.shear);
    store3<Lanes>(b.vtx, b.vty, b.vtz, l, Tangential::tangential_velocity<Lanes>(rv, n));
  }
  // 3. The rescaling to the old magnitude, when the contact holds a shear force (only a
  // pair that touched before does).
  for (int l = 0; l < b.size; l += w)
    Lanes::store(b.rescale + l,
                 Tangential::rescale<Lanes>(Lanes::load(b.before2 + l), Lanes::load(b.after2 + l)));
}

/// Stages 1 to 3 of update, on the whole batch.
template <class Lanes>
[[gnu::always_inline]] inline void prepare(ContactBatch& b, double dt) {
  // 1. Distance, normal and overlap.
  for (int l = 0; l < b.size; l += Lanes::width)
    store_normal_and_overlap<Lanes>(b, l, load3<Lanes>(b.dx, b.dy, b.dz, l),
                                    Lanes::load(b.dist2 + l), Lanes::load(b.reach + l));
  prepare_after_normals<Lanes>(b, dt);
}

/// Stage 4 of update on the group of lanes from l, after prepare: the normal part's force,
/// the tangential part's increment and Coulomb cap.
template <class Lanes>
[[gnu::always_inline]] inline GroupForces<Lanes>
forces_of_group(const ContactBatch& b, int l, double stiffness_ratio, double tan_phi, double dt) {
  using V = typename Lanes::V;
  using W = simd::V3<Lanes>;
  const V half = Lanes::splat(0.5);
  GroupForces<Lanes> g;
  g.normal = load3<Lanes>(b.nx, b.ny, b.nz, l);
  const W& n = g.normal;
  const V overlap = Lanes::load(b.overlap + l);
  const V kn = Lanes::load(b.kn + l);
  const V fn = contact_parts::LinearNormal::force<Lanes>(kn, overlap);
  const typename Tangential::Turned<Lanes> turned{
      load3<Lanes>(b.tux, b.tuy, b.tuz, l), Lanes::load(b.before2 + l), Lanes::load(b.after2 + l)};
  const W shear = Tangential::step<Lanes>(
                      turned, Lanes::load(b.rescale + l), kn, load3<Lanes>(b.vtx, b.vty, b.vtz, l),
                      Lanes::splat(stiffness_ratio), Lanes::splat(dt), fn, Lanes::splat(tan_phi))
                      .shear;

  const W moment = cross(n, shear);
  const V arm_i = Lanes::load(b.ri + l) - half * overlap;
  const V arm_j = Lanes::load(b.rj + l) - half * overlap;
  g.fn = fn;
  g.shear = shear;
  g.force = add(scale(fn, n), shear);
  g.moment_i = scale(arm_i, moment);
  g.torque_j = scale(-arm_j, moment);
  return g;
}

template <class Lanes>
[[gnu::always_inline]] inline void update(ContactBatch& b, double stiffness_ratio, double tan_phi,
                                          double dt) {
  prepare<Lanes>(b, dt);
  // 4. Increment, normal force and Coulomb cap.
  for (int l = 0; l < b.size; l += Lanes::width) {
    const GroupForces<Lanes> g = forces_of_group<Lanes>(b, l, stiffness_ratio, tan_phi, dt);
    Lanes::store(b.fn + l, g.fn);
    store3<Lanes>(b.sx, b.sy, b.sz, l, g.shear);
    store3<Lanes>(b.fx, b.fy, b.fz, l, g.force);
    store3<Lanes>(b.mix, b.miy, b.miz, l, g.moment_i);
    store3<Lanes>(b.tjx, b.tjy, b.tjz, l, g.torque_j);
  }
}

} // namespace gouge::contact_batch_kernel
