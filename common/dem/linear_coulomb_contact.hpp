// Linear elastic contact with a Coulomb slider (Cundall & Strack 1979), in
// YADE's conventions (DESIGN.md §2): F_n = k_n δ, k_n = 2 E r1 r2 / (r1 + r2),
// k_s = ratio · k_n, incremental shear force rotated with the contact frame,
// |F_t| <= F_n tan φ. Pure functions of one contact, and the same law on a batch of
// particle contacts two at a time (SSE2 lanes); no I/O.
#pragma once

#include "core/scene.hpp"
#include "core/vec.hpp"

#include <cmath>
#include <emmintrin.h>

namespace gouge {

struct ContactLawParams {
  double contact_modulus = 1e9;       ///< Pa, E
  double stiffness_ratio = 0.25;      ///< k_s / k_n
  double friction_angle_rad = 0.5236; ///< rad, φ
  double tan_friction() const { return std::tan(friction_angle_rad); }
};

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

/// Updates the contact's stored state (normal, normal_force, shear_force, touching) and
/// returns the forces. k_n is the pair's normal stiffness; tan_phi the friction.
[[gnu::always_inline]] inline ContactResult update_contact(Contact& c, const ContactKinematics& k,
                                                           double k_n, double stiffness_ratio,
                                                           double tan_phi, double dt) {
  Vec3 shear = c.touching ? rotate_shear_force(c.shear_force, c.normal, k.normal, k.spin_sum, dt)
                          : Vec3::Zero();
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
  c.touching = true;
  c.normal = k.normal;
  c.normal_force = fn;
  c.shear_force = shear;
  r.force = fn * k.normal + shear;
  r.moment_dir = k.normal.cross(shear);
  return r;
}

/// Particle-particle contacts in structure-of-arrays form, for update_contact_batch: the
/// law of update_contact with the kinematics of the contact effect (normal from the branch
/// vector, lever arms r − δ/2), evaluated two contacts per instruction. Independent
/// contacts side by side let the long sqrt → div → rotation → sqrt → div chain of one
/// contact overlap with its neighbours'. Every lane performs exactly the scalar operations
/// of update_contact in the same order (selects instead of branches), so the results are
/// bit-identical to the one-contact path.
struct ContactBatch {
  static constexpr int capacity = 32; ///< lanes; even
  int size = 0;
  // Inputs, per lane.
  alignas(16) double dx[capacity], dy[capacity], dz[capacity];    ///< m, branch vector i → j
  alignas(16) double dist2[capacity];                             ///< m², |d|²
  alignas(16) double reach[capacity];                             ///< m, r_i + r_j
  alignas(16) double ri[capacity], rj[capacity];                  ///< m
  alignas(16) double kn[capacity];                                ///< N/m
  alignas(16) double dvx[capacity], dvy[capacity], dvz[capacity]; ///< m/s, v_j − v_i
  alignas(16) double wix[capacity], wiy[capacity], wiz[capacity]; ///< rad/s, ω_i
  alignas(16) double wjx[capacity], wjy[capacity], wjz[capacity]; ///< rad/s, ω_j
  alignas(16) double onx[capacity], ony[capacity], onz[capacity]; ///< stored normal
  alignas(16) double osx[capacity], osy[capacity], osz[capacity]; ///< N, stored F_t
  alignas(16) double touching[capacity]; ///< 1 when the contact touched at the last step
  // Outputs, per lane.
  alignas(16) double nx[capacity], ny[capacity], nz[capacity];    ///< new unit normal
  alignas(16) double fn[capacity];                                ///< N, normal force
  alignas(16) double sx[capacity], sy[capacity], sz[capacity];    ///< N, new F_t
  alignas(16) double fx[capacity], fy[capacity], fz[capacity];    ///< N, force on j
  alignas(16) double mix[capacity], miy[capacity], miz[capacity]; ///< arm_i · n × F_t
  alignas(16) double tjx[capacity], tjy[capacity], tjz[capacity]; ///< N m, torque on j

  /// A lane that touches nothing (zero stored force, unit distance), to pad an odd size.
  void pad_lane(int l) {
    dx[l] = dy[l] = dz[l] = 0;
    dist2[l] = reach[l] = ri[l] = rj[l] = 1;
    kn[l] = 0;
    dvx[l] = dvy[l] = dvz[l] = wix[l] = wiy[l] = wiz[l] = wjx[l] = wjy[l] = wjz[l] = 0;
    onx[l] = ony[l] = onz[l] = osx[l] = osy[l] = osz[l] = touching[l] = 0;
  }
};

namespace contact_lanes {
using V = __m128d;
struct V3 {
  V x, y, z;
};
[[gnu::always_inline]] inline V load(const double* p) {
  return _mm_load_pd(p);
}
[[gnu::always_inline]] inline V3 load(const double* x, const double* y, const double* z, int l) {
  return {load(x + l), load(y + l), load(z + l)};
}
[[gnu::always_inline]] inline void store(double* x, double* y, double* z, int l, const V3& v) {
  _mm_store_pd(x + l, v.x);
  _mm_store_pd(y + l, v.y);
  _mm_store_pd(z + l, v.z);
}
[[gnu::always_inline]] inline V splat(double a) {
  return _mm_set1_pd(a);
}
/// mask ? a : b, lane by lane (mask all ones or all zeros).
[[gnu::always_inline]] inline V select(V mask, V a, V b) {
  return _mm_or_pd(_mm_and_pd(mask, a), _mm_andnot_pd(mask, b));
}
[[gnu::always_inline]] inline V3 select(V mask, const V3& a, const V3& b) {
  return {select(mask, a.x, b.x), select(mask, a.y, b.y), select(mask, a.z, b.z)};
}
// Eigen's order of operations for Vector3d: dot sums (x + y) + z; cross as in OrthoMethods.
[[gnu::always_inline]] inline V dot(const V3& a, const V3& b) {
  return (a.x * b.x + a.y * b.y) + a.z * b.z;
}
[[gnu::always_inline]] inline V3 cross(const V3& a, const V3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
[[gnu::always_inline]] inline V3 operator*(V s, const V3& a) {
  return {s * a.x, s * a.y, s * a.z};
}
[[gnu::always_inline]] inline V3 operator+(const V3& a, const V3& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
[[gnu::always_inline]] inline V3 operator-(const V3& a, const V3& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
} // namespace contact_lanes

/// update_contact on every lane of b (inputs → outputs); the stored state is left to the
/// caller, which writes the outputs back in contact order.
inline void update_contact_batch(ContactBatch& b, double stiffness_ratio, double tan_phi,
                                 double dt) {
  using namespace contact_lanes;
  const V zero = _mm_setzero_pd(), one = splat(1), half = splat(0.5);
  const V half_dt = splat(0.5 * dt), ratio = splat(stiffness_ratio), step = splat(dt);
  const V friction = splat(tan_phi);
  for (int l = 0; l < b.size; l += 2) {
    // Kinematics, as ContactEffect::add_forces forms them.
    const V3 d = load(b.dx, b.dy, b.dz, l);
    const V dist = _mm_sqrt_pd(load(b.dist2 + l));
    const V overlap = load(b.reach + l) - dist;
    const V3 n = (one / dist) * d;
    const V arm_i = load(b.ri + l) - half * overlap;
    const V arm_j = load(b.rj + l) - half * overlap;
    const V3 wi = load(b.wix, b.wiy, b.wiz, l), wj = load(b.wjx, b.wjy, b.wjz, l);
    const V3 rv = load(b.dvx, b.dvy, b.dvz, l) - cross(arm_j * wj + arm_i * wi, n);
    const V3 spin = wi + wj;

    // rotate_shear_force, when the contact touched before and holds a shear force.
    const V3 old_shear = load(b.osx, b.osy, b.osz, l);
    const V before2 = dot(old_shear, old_shear);
    V3 s = old_shear - cross(old_shear, cross(load(b.onx, b.ony, b.onz, l), n));
    s = s - cross(s, (half_dt * dot(n, spin)) * n);
    s = s - dot(s, n) * n;
    const V after2 = dot(s, s);
    const V keep = _mm_and_pd(
        _mm_and_pd(_mm_cmpgt_pd(load(b.touching + l), zero), _mm_cmpneq_pd(before2, zero)),
        _mm_cmpgt_pd(after2, zero));
    V3 shear = select(keep, _mm_sqrt_pd(before2 / after2) * s, V3{zero, zero, zero});

    // Increment, normal force and Coulomb cap.
    const V3 vt = rv - dot(rv, n) * n;
    const V kn = load(b.kn + l);
    shear = shear - ((ratio * kn) * step) * vt;
    const V fn = kn * overlap;
    const V cap = fn * friction;
    const V s2 = dot(shear, shear);
    shear = select(_mm_cmpgt_pd(s2, cap * cap), cap / _mm_sqrt_pd(s2), one) * shear;

    const V3 moment = cross(n, shear);
    store(b.nx, b.ny, b.nz, l, n);
    _mm_store_pd(b.fn + l, fn);
    store(b.sx, b.sy, b.sz, l, shear);
    store(b.fx, b.fy, b.fz, l, fn * n + shear);
    store(b.mix, b.miy, b.miz, l, arm_i * moment);
    store(b.tjx, b.tjy, b.tjz, l, (-arm_j) * moment);
  }
}

/// A contact is sliding when |F_t| reaches F_n tan φ, to round-off.
inline bool is_sliding(const Contact& c, double tan_phi) {
  return c.touching && c.shear_force.norm() >= c.normal_force * tan_phi * (1 - 1e-9);
}

} // namespace gouge
