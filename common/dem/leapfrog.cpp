#include "dem/leapfrog.hpp"
#include "core/parallel.hpp"
#include "core/simd.hpp"
#include "dem/leapfrog_lanes.hpp"

#include <algorithm>
#include <cmath>
#include <emmintrin.h>

namespace gouge {

namespace {
/// Quaternion of the rotation vector `turn` (|turn|² = angle2). Steps turn by < 1e-3 rad,
/// where the Taylor series of cos(a/2) and sin(a/2)/a to a⁴ are exact in double precision
/// (next terms ~a⁶/46080 < 1e-22); larger turns take the trigonometric path.
Quat small_rotation(const Vec3& turn, double angle2) {
  if (angle2 < 1e-6) {
    const double w = 1 - angle2 / 8 + angle2 * angle2 / 384;
    const double s = 0.5 - angle2 / 48 + angle2 * angle2 / 3840;
    return Quat(w, s * turn.x(), s * turn.y(), s * turn.z());
  }
  const double angle = std::sqrt(angle2);
  return Quat(Eigen::AngleAxisd(angle, turn / angle));
}

/// One particle's step (the scalar path).
[[gnu::always_inline]] inline void integrate_one(Particles& P, const PeriodicCell& cell,
                                                 const Vec3 plate_v[2], double dt,
                                                 std::ptrdiff_t p) {
  const int plate = Scene::plate_of_group(P.group[p]);
  if (plate >= 0) {
    P.velocity[p] = plate_v[plate];
    P.angular_velocity[p].setZero();
    P.position[p] = cell.wrap(P.position[p] + dt * P.velocity[p]);
    return;
  }
  P.velocity[p] += (dt / P.mass[p]) * P.force[p];
  P.position[p] = cell.wrap(P.position[p] + dt * P.velocity[p]);
  Vec3& w = P.angular_velocity[p];
  w += (dt / P.inertia[p]) * P.torque[p];
  const Vec3 turn = dt * w;
  P.rotation[p] += turn;
  const double angle2 = turn.squaredNorm();
  if (angle2 > 0) {
    P.orientation[p] = (small_rotation(turn, angle2) * P.orientation[p]);
    P.orientation[p].normalize();
  }
}
} // namespace

void integrate_leapfrog(Scene& scene, LeapfrogPath path) {
  auto& P = scene.particles;
  const double dt = scene.clock.dt;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(P.size());
  const Vec3 plate_v[2] = {scene.plates[kBottom].velocity, scene.plates[kTop].velocity};
  // Four consecutive particles at a time: where the processor has AVX2, four free ones
  // that neither cross a periodic face nor turn far go through integrate_four_avx2 (the
  // same bits), the others one by one.
  static const bool avx2 = simd::supports(simd::Lanes::avx2);
  const bool lanes = avx2 && path == LeapfrogPath::best;
  const LeapfrogArrays arrays{P.group.data(),
                              P.mass.data(),
                              P.inertia.data(),
                              P.force.data(),
                              P.torque.data(),
                              P.position.data(),
                              P.velocity.data(),
                              P.angular_velocity.data(),
                              P.rotation.data(),
                              P.orientation.data(),
                              dt,
                              scene.cell.size.x(),
                              scene.cell.size.z()};
  const std::ptrdiff_t groups = (n + 3) / 4;
#pragma omp parallel for schedule(static) if (n >= min_parallel_items())
  for (std::ptrdiff_t g = 0; g < groups; ++g) {
    const std::ptrdiff_t p = 4 * g;
    if (lanes && p + 4 <= n && integrate_four_avx2(arrays, p)) continue;
    for (std::ptrdiff_t q = p; q < std::min(p + 4, n); ++q)
      integrate_one(P, scene.cell, plate_v, dt, q);
  }
  for (auto& plate : scene.plates)
    plate.position += dt * plate.velocity;
}

void collect_glued_forces(Scene& scene) {
  const auto& P = scene.particles;
  const std::size_t n = P.size();
  const int* const group = P.group.data();
  Vec3 sum[2] = {Vec3::Zero(), Vec3::Zero()};
  // Serial (the sums keep particle order), so the free particles' groups are skipped
  // eight at a time: most particles are free, the glued ones in a few runs. Within those
  // runs glued and free particles mix, where a branch on each one's group mispredicts
  // often: so each plate's glued particles are listed without a branch, then summed, a
  // chunk at a time (5.2 -> 3.8 us a call on the paper's shear state).
  constexpr std::size_t kChunk = 256;
  std::int32_t listed[2][kChunk + 8];
  std::size_t count[2] = {0, 0};
  auto sum_listed = [&](int plate) {
    for (std::size_t k = 0; k < count[plate]; ++k)
      sum[plate] += P.force[listed[plate][k]];
    count[plate] = 0;
  };
  auto list = [&](std::size_t q) {
    const int g = group[q];
    listed[kBottom][count[kBottom]] = static_cast<std::int32_t>(q);
    count[kBottom] += g == static_cast<int>(Group::BottomPlate);
    listed[kTop][count[kTop]] = static_cast<std::int32_t>(q);
    count[kTop] += g == static_cast<int>(Group::TopPlate);
  };
  std::size_t p = 0;
  static_assert(static_cast<int>(Group::Free) == 0);
  for (; p + 8 <= n; p += 8) {
    const __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(group + p));
    const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(group + p + 4));
    if (_mm_movemask_epi8(_mm_cmpeq_epi32(_mm_or_si128(a, b), _mm_setzero_si128())) == 0xFFFF)
      continue;
    for (std::size_t q = p; q < p + 8; ++q)
      list(q);
    for (int plate : {kBottom, kTop})
      if (count[plate] >= kChunk) sum_listed(plate);
  }
  for (; p < n; ++p)
    list(p);
  sum_listed(kBottom);
  sum_listed(kTop);
  // The glued particle's force is what acts on the plate through it.
  scene.plates[kBottom].force += sum[kBottom];
  scene.plates[kTop].force += sum[kTop];
}

} // namespace gouge
