#include "dem/leapfrog.hpp"
#include "core/parallel.hpp"

#include <cmath>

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
} // namespace

void integrate_leapfrog(Scene& scene) {
  auto& P = scene.particles;
  const double dt = scene.clock.dt;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(P.size());
  const Vec3 plate_v[2] = {scene.plates[kBottom].velocity, scene.plates[kTop].velocity};
#pragma omp parallel for schedule(static) if (n >= min_parallel_items())
  for (std::ptrdiff_t p = 0; p < n; ++p) {
    const int plate = Scene::plate_of_group(P.group[p]);
    if (plate >= 0) {
      P.velocity[p] = plate_v[plate];
      P.angular_velocity[p].setZero();
      P.position[p] = scene.cell.wrap(P.position[p] + dt * P.velocity[p]);
      continue;
    }
    P.velocity[p] += (dt / P.mass[p]) * P.force[p];
    P.position[p] = scene.cell.wrap(P.position[p] + dt * P.velocity[p]);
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
  for (auto& plate : scene.plates)
    plate.position += dt * plate.velocity;
}

void collect_glued_forces(Scene& scene) {
  const auto& P = scene.particles;
  Vec3 sum[2] = {Vec3::Zero(), Vec3::Zero()};
  for (std::size_t p = 0; p < P.size(); ++p) {
    const int plate = Scene::plate_of_group(P.group[p]);
    if (plate >= 0) sum[plate] += P.force[p];
  }
  // The glued particle's force is what acts on the plate through it.
  scene.plates[kBottom].force += sum[kBottom];
  scene.plates[kTop].force += sum[kTop];
}

} // namespace gouge
