#include "spring_coupling.hpp"

#include "core/random.hpp"

#include <algorithm>
#include <cmath>

namespace gouge::pfv::testing {

double paper_time_step(const Scene& s) {
  double rmin = 1;
  for (double r : s.particles.radius)
    rmin = std::min(rmin, r);
  return 0.5 * rmin * std::sqrt(2600 / kSpringModulus);
}

void shake(Scene& s, double speed, std::uint64_t seed) {
  Random rng(seed);
  for (Vec3& v : s.particles.velocity)
    v = speed * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
}

double mechanical_energy(const Scene& s) {
  const double E = kSpringModulus;
  double e = 0;
  const auto& P = s.particles;
  for (std::size_t i = 0; i < P.size(); ++i) {
    e += 0.5 * P.mass[i] * P.velocity[i].squaredNorm();
    for (std::size_t j = i + 1; j < P.size(); ++j) {
      const double d = s.cell.shortest(P.position[j] - P.position[i]).norm();
      const double ov = P.radius[i] + P.radius[j] - d;
      if (ov > 0)
        e += 0.5 * 2 * E * P.radius[i] * P.radius[j] / (P.radius[i] + P.radius[j]) * ov * ov;
    }
    for (int k = 0; k < 2; ++k) {
      const double h = k == kBottom ? P.position[i].y() - s.plates[k].position.y()
                                    : s.plates[k].position.y() - P.position[i].y();
      const double ov = P.radius[i] - h;
      if (ov > 0) e += 0.5 * 2 * E * P.radius[i] * ov * ov;
    }
  }
  return e;
}

void run_coupled(Scene& s, PfvEffect& fluid, int steps) {
  for (int i = 0; i < steps; ++i) {
    fluid.before_forces(s);
    add_spring_forces(s, kSpringModulus);
    fluid.add_forces(s);
    leapfrog(s);
  }
}

} // namespace gouge::pfv::testing
