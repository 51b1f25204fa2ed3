#include "dem/local_damping.hpp"
#include "core/parallel.hpp"

namespace gouge {

namespace {
inline double damped(double f, double v, double lambda) {
  const double s = f * v;
  return s > 0 ? f * (1 - lambda) : s < 0 ? f * (1 + lambda) : f;
}
} // namespace

void LocalDamping::before_integration(Scene& scene) {
  auto& P = scene.particles;
  const double l = params_.coefficient;
  if (l == 0) return;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(P.size());
#pragma omp parallel for schedule(static) if (n >= min_parallel_items())
  for (std::ptrdiff_t p = 0; p < n; ++p) {
    if (!P.is_free(p)) continue;
    for (int k = 0; k < 3; ++k) {
      P.force[p][k] = damped(P.force[p][k], P.velocity[p][k], l);
      P.torque[p][k] = damped(P.torque[p][k], P.angular_velocity[p][k], l);
    }
  }
}

} // namespace gouge
