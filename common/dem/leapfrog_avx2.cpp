// The AVX2 path of the leapfrog update (leapfrog_lanes.hpp). This file is compiled with
// -mavx2 and without fused multiply-add (common/CMakeLists.txt), and only called when
// simd::supports(simd::Lanes::avx2).
#include "core/simd_lanes.hpp"
#include "dem/leapfrog_lanes.hpp"

#include <limits>

namespace gouge {

namespace {

using L = simd::Avx2;
using V = L::V;

static_assert(sizeof(Vec3) == 3 * sizeof(double) && sizeof(Quat) == 4 * sizeof(double));

/// Four consecutive Vec3 (twelve doubles) as three vectors: (x0 y0 z0 x1) (y1 z1 x2 y2)
/// (z2 x3 y3 z3).
struct Packed3 {
  V a, b, c;
};
[[gnu::always_inline]] inline Packed3 load3(const Vec3* v) {
  const double* d = v->data();
  return {_mm256_loadu_pd(d), _mm256_loadu_pd(d + 4), _mm256_loadu_pd(d + 8)};
}
[[gnu::always_inline]] inline void store3(Vec3* v, const Packed3& x) {
  double* d = v->data();
  _mm256_storeu_pd(d, x.a);
  _mm256_storeu_pd(d + 4, x.b);
  _mm256_storeu_pd(d + 8, x.c);
}
/// One value per particle (s0 s1 s2 s3) spread over the packed layout's components.
[[gnu::always_inline]] inline Packed3 spread(V s) {
  return {_mm256_permute4x64_pd(s, 0x40),  // s0 s0 s0 s1
          _mm256_permute4x64_pd(s, 0xA5),  // s1 s1 s2 s2
          _mm256_permute4x64_pd(s, 0xFE)}; // s2 s3 s3 s3
}
/// x + s · y, component by component, as Eigen's `x + s * y` on each Vec3.
[[gnu::always_inline]] inline Packed3 add_scaled(const Packed3& x, const Packed3& s,
                                                 const Packed3& y) {
  return {x.a + s.a * y.a, x.b + s.b * y.b, x.c + s.c * y.c};
}
/// The packed layout's components as one vector each: (x0 x1 x2 x3), (y…), (z…).
[[gnu::always_inline]] inline void components(const Packed3& p, V& x, V& y, V& z) {
  x = _mm256_permute4x64_pd(_mm256_blend_pd(_mm256_blend_pd(p.a, p.b, 0x4), p.c, 0x2), 0x6C);
  y = _mm256_permute4x64_pd(_mm256_blend_pd(_mm256_blend_pd(p.a, p.b, 0x9), p.c, 0x4), 0xB1);
  z = _mm256_permute4x64_pd(_mm256_blend_pd(_mm256_blend_pd(p.a, p.b, 0x2), p.c, 0x9), 0xC6);
}
[[gnu::always_inline]] inline bool all(V mask) {
  return _mm256_movemask_pd(mask) == 0xF;
}
[[gnu::always_inline]] inline V select(V mask, V a, V b) {
  return _mm256_blendv_pd(b, a, mask);
}

} // namespace

bool integrate_four_avx2(const LeapfrogArrays& a, std::ptrdiff_t p) {
  // All four free (group 0).
  const __m128i groups = _mm_loadu_si128(reinterpret_cast<const __m128i*>(a.group + p));
  if (!_mm_testz_si128(groups, groups)) return false;

  const V dt = _mm256_set1_pd(a.dt);
  const Packed3 dt3{dt, dt, dt};
  // v += (dt / m) F; x += dt v.
  const Packed3 velocity = add_scaled(load3(a.velocity + p),
                                      spread(dt / _mm256_loadu_pd(a.mass + p)), load3(a.force + p));
  const Packed3 position = add_scaled(load3(a.position + p), dt3, velocity);
  // Inside the cell along x and z (Cell::wrap leaves such a coordinate as it is); y free.
  const double inf = std::numeric_limits<double>::infinity(), lx = a.cell_x, lz = a.cell_z;
  const Packed3 low{_mm256_setr_pd(0, -inf, 0, 0), _mm256_setr_pd(-inf, 0, 0, -inf),
                    _mm256_setr_pd(0, 0, -inf, 0)};
  const Packed3 high{_mm256_setr_pd(lx, inf, lz, lx), _mm256_setr_pd(inf, lz, lx, inf),
                     _mm256_setr_pd(lz, lx, inf, lz)};
  auto inside = [](V x, V lo, V hi) {
    return _mm256_and_pd(_mm256_cmp_pd(x, lo, _CMP_GE_OQ), _mm256_cmp_pd(x, hi, _CMP_LT_OQ));
  };
  if (!all(_mm256_and_pd(
          _mm256_and_pd(inside(position.a, low.a, high.a), inside(position.b, low.b, high.b)),
          inside(position.c, low.c, high.c))))
    return false;

  // ω += (dt / I) T; turn = dt ω; rotation += turn.
  const Packed3 spin = add_scaled(load3(a.angular_velocity + p),
                                  spread(dt / _mm256_loadu_pd(a.inertia + p)), load3(a.torque + p));
  const Packed3 turn{dt * spin.a, dt * spin.b, dt * spin.c};
  const Packed3 rotation0 = load3(a.rotation + p);
  const Packed3 rotation{rotation0.a + turn.a, rotation0.b + turn.b, rotation0.c + turn.c};
  V tx, ty, tz;
  components(turn, tx, ty, tz);
  const V angle2 = (tx * tx + ty * ty) + tz * tz; // Vec3::squaredNorm's order
  const V small = _mm256_cmp_pd(angle2, _mm256_set1_pd(1e-6), _CMP_LT_OQ);
  if (!all(small)) return false; // the trigonometric path (or a non-finite turn)

  // small_rotation's series: w = 1 − a²/8 + a⁴/384, s = 1/2 − a²/48 + a⁴/3840.
  const V aw =
      (_mm256_set1_pd(1) - angle2 / _mm256_set1_pd(8)) + angle2 * angle2 / _mm256_set1_pd(384);
  const V s =
      (_mm256_set1_pd(0.5) - angle2 / _mm256_set1_pd(48)) + angle2 * angle2 / _mm256_set1_pd(3840);
  const V ax = s * tx, ay = s * ty, az = s * tz;
  // The orientations (x y z w each) as components.
  double* const q = a.orientation[p].coeffs().data();
  V bx, by, bz, bw;
  L::transpose(_mm256_loadu_pd(q), _mm256_loadu_pd(q + 4), _mm256_loadu_pd(q + 8),
               _mm256_loadu_pd(q + 12), bx, by, bz, bw);
  // Eigen's SSE2 quaternion product a · b (Geometry_SIMD.h), term by term.
  const V rx = (aw * bx + ay * bz) - (az * by - ax * bw);
  const V ry = (aw * by + ay * bw) + (az * bx - ax * bz);
  const V rz = (aw * bz - ay * bx) + (az * bw + ax * by);
  const V rw = (aw * bw - ay * by) - (az * bz + ax * bx);
  // normalize(): |q|² as Eigen's two-lane reduction, (x² + z²) + (y² + w²), then q / |q|
  // when |q|² > 0.
  const V norm2 = (rx * rx + rz * rz) + (ry * ry + rw * rw);
  const V norm = _mm256_sqrt_pd(norm2);
  const V positive = _mm256_cmp_pd(norm2, _mm256_setzero_pd(), _CMP_GT_OQ);
  // The orientation changes only where the particle turned (angle² > 0).
  const V turned = _mm256_cmp_pd(angle2, _mm256_setzero_pd(), _CMP_GT_OQ);
  const V nx = select(turned, select(positive, rx / norm, rx), bx);
  const V ny = select(turned, select(positive, ry / norm, ry), by);
  const V nz = select(turned, select(positive, rz / norm, rz), bz);
  const V nw = select(turned, select(positive, rw / norm, rw), bw);

  store3(a.velocity + p, velocity);
  store3(a.position + p, position);
  store3(a.angular_velocity + p, spin);
  store3(a.rotation + p, rotation);
  V o0, o1, o2, o3;
  L::transpose(nx, ny, nz, nw, o0, o1, o2, o3);
  _mm256_storeu_pd(q, o0);
  _mm256_storeu_pd(q + 4, o1);
  _mm256_storeu_pd(q + 8, o2);
  _mm256_storeu_pd(q + 12, o3);
  return true;
}

} // namespace gouge
