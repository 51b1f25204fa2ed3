#include "core/effect.hpp"
#include "core/parallel.hpp"

namespace gouge {

void Effect::set_forces(Scene& scene) {
  zero_particle_forces(scene);
  add_forces(scene);
}

void zero_particle_forces(Scene& scene) {
  auto& P = scene.particles;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(P.size());
#pragma omp parallel for schedule(static) if (n >= min_parallel_items())
  for (std::ptrdiff_t p = 0; p < n; ++p) {
    P.force[p].setZero();
    P.torque[p].setZero();
  }
}

} // namespace gouge
