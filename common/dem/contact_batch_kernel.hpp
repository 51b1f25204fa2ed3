// The body of update_contact_batch, written once for any lane width. Included only by
// contact_batch.cpp (SSE2), contact_batch_avx2.cpp and contact_direct_avx2.cpp (AVX2) and
// contact_batch_avx512.cpp (AVX-512), each with its own lane type declared in an
// anonymous namespace, so the instantiations never merge at link time.
#pragma once

#include "core/simd_lanes.hpp"
#include "dem/contact_batch.hpp"

namespace gouge::contact_batch_kernel {

using simd::add;
using simd::cross;
using simd::dot;
using simd::scale;
using simd::sub;

template <class Lanes>
[[gnu::always_inline]] inline void update(ContactBatch& b, double stiffness_ratio, double tan_phi,
                                          double dt) {
  using V = typename Lanes::V;
  using W = simd::V3<Lanes>;
  auto load3 = [](const double* x, const double* y, const double* z, int l) {
    return W{Lanes::load(x + l), Lanes::load(y + l), Lanes::load(z + l)};
  };
  auto store3 = [](double* x, double* y, double* z, int l, const W& v) {
    Lanes::store(x + l, v.x);
    Lanes::store(y + l, v.y);
    Lanes::store(z + l, v.z);
  };
  const V zero = Lanes::zero(), one = Lanes::splat(1), half = Lanes::splat(0.5);
  const V half_dt = Lanes::splat(0.5 * dt), ratio = Lanes::splat(stiffness_ratio);
  const V step = Lanes::splat(dt), friction = Lanes::splat(tan_phi);
  for (int l = 0; l < b.size; l += Lanes::width) {
    // Kinematics, as ContactEffect::add_forces forms them.
    const W d = load3(b.dx, b.dy, b.dz, l);
    const V dist = Lanes::sqrt(Lanes::load(b.dist2 + l));
    const V overlap = Lanes::load(b.reach + l) - dist;
    const W n = scale(one / dist, d);
    const V arm_i = Lanes::load(b.ri + l) - half * overlap;
    const V arm_j = Lanes::load(b.rj + l) - half * overlap;
    const W wi = load3(b.wix, b.wiy, b.wiz, l), wj = load3(b.wjx, b.wjy, b.wjz, l);
    const W rv =
        sub(load3(b.dvx, b.dvy, b.dvz, l), cross(add(scale(arm_j, wj), scale(arm_i, wi)), n));
    const W spin = add(wi, wj);

    // rotate_shear_force, when the contact holds a shear force (only a pair that touched
    // before does).
    const W old_shear = load3(b.osx, b.osy, b.osz, l);
    const V before2 = dot(old_shear, old_shear);
    W s = sub(old_shear, cross(old_shear, cross(load3(b.onx, b.ony, b.onz, l), n)));
    s = sub(s, cross(s, scale(half_dt * dot(n, spin), n)));
    s = sub(s, scale(dot(s, n), n));
    const V after2 = dot(s, s);
    const V keep = Lanes::both(Lanes::not_equal(before2, zero), Lanes::greater(after2, zero));
    const V rescale = Lanes::sqrt(before2 / after2);
    W shear = {Lanes::select(keep, rescale * s.x, zero), Lanes::select(keep, rescale * s.y, zero),
               Lanes::select(keep, rescale * s.z, zero)};

    // Increment, normal force and Coulomb cap.
    const W vt = sub(rv, scale(dot(rv, n), n));
    const V kn = Lanes::load(b.kn + l);
    shear = sub(shear, scale((ratio * kn) * step, vt));
    const V fn = kn * overlap;
    const V cap = fn * friction;
    const V s2 = dot(shear, shear);
    shear = scale(Lanes::select(Lanes::greater(s2, cap * cap), cap / Lanes::sqrt(s2), one), shear);

    const W moment = cross(n, shear);
    store3(b.nx, b.ny, b.nz, l, n);
    Lanes::store(b.fn + l, fn);
    store3(b.sx, b.sy, b.sz, l, shear);
    store3(b.fx, b.fy, b.fz, l, add(scale(fn, n), shear));
    store3(b.mix, b.miy, b.miz, l, scale(arm_i, moment));
    store3(b.tjx, b.tjy, b.tjz, l, scale(-arm_j, moment));
  }
}

} // namespace gouge::contact_batch_kernel
