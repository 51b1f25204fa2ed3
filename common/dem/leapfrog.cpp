#include "dem/leapfrog.hpp"
#include "core/parallel.hpp"

#include <cmath>

namespace gouge {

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
    const double angle = turn.norm();
    if (angle > 0) {
      P.orientation[p] = (Quat(Eigen::AngleAxisd(angle, turn / angle)) * P.orientation[p]);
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
