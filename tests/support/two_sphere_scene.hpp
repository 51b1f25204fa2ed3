// Small hand-built scenes for contact-law tests.
#pragma once

#include "core/scene.hpp"

#include <cmath>

namespace gouge::testing {

/// Two free spheres in a large periodic cell with plates far away.
inline Scene two_spheres(double r1, double r2, const Vec3& x1, const Vec3& x2, double cell = 1e-2,
                         double density = 2600) {
  Scene s;
  s.cell.size = Vec3(cell, cell, cell);
  s.particles.resize(2);
  const double r[2] = {r1, r2};
  const Vec3 x[2] = {x1, x2};
  for (int p = 0; p < 2; ++p) {
    s.particles.id[p] = p;
    s.particles.radius[p] = r[p];
    s.particles.mass[p] = density * 4.0 / 3.0 * M_PI * std::pow(r[p], 3);
    s.particles.inertia[p] = 0.4 * s.particles.mass[p] * r[p] * r[p];
    s.particles.position[p] = x[p];
  }
  s.plates[kBottom].position = Vec3(0, -cell, 0);
  s.plates[kTop].position = Vec3(0, 2 * cell, 0);
  return s;
}

} // namespace gouge::testing
