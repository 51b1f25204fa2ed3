// The three porosity definitions of measure() against a hand computation on a packing
// of three spheres: one glued to each plate and one free.
#include "dem/observables.hpp"
#include "two_sphere_scene.hpp"

#include <gtest/gtest.h>

using namespace gouge;

namespace {

double ball(double r) {
  return 4.0 / 3.0 * M_PI * r * r * r;
}

// Cell 4 mm × (y informational) × 5 mm; plates at y = 0 and y = 3 mm. Sphere 0 (r = 0.5 mm)
// glued to the bottom plate with its centre at 0.5 mm, sphere 1 (r = 0.4 mm) glued to the
// top with its centre at 2.6 mm, sphere 2 (r = 0.3 mm) free at mid-gap.
Scene three_spheres() {
  Scene s = gouge::testing::two_spheres(0.5e-3, 0.4e-3, Vec3(1e-3, 0.5e-3, 1e-3),
                                        Vec3(3e-3, 2.6e-3, 4e-3), 1e-2);
  s.cell.size = Vec3(4e-3, 3e-3, 5e-3);
  s.plates[kBottom].position = Vec3(0, 0, 0);
  s.plates[kTop].position = Vec3(0, 3e-3, 0);
  s.particles.resize(3);
  s.particles.id[2] = 2;
  s.particles.radius[2] = 0.3e-3;
  s.particles.mass[2] = 2600 * ball(0.3e-3);
  s.particles.inertia[2] = 0.4 * s.particles.mass[2] * 0.09e-6;
  s.particles.position[2] = Vec3(2e-3, 1.5e-3, 2.5e-3);
  s.particles.group[0] = static_cast<int>(Group::BottomPlate);
  s.particles.group[1] = static_cast<int>(Group::TopPlate);
  s.particles.group[2] = static_cast<int>(Group::Free);
  return s;
}

} // namespace

// V = gap · Lx · Lz = 3 mm · 4 mm · 5 mm = 60 mm³. The gap porosity counts the three balls;
// the group's definition counts only the free one, although the glued ones lie in V.
// Both are one division of hand-summed volumes: equal to round-off (1e-12 relative).
TEST(Observables, GapAndFreeParticlePorositiesMatchAHandComputation) {
  const Scene s = three_spheres();
  const double V = 3e-3 * 4e-3 * 5e-3;
  const double all = ball(0.5e-3) + ball(0.4e-3) + ball(0.3e-3);
  const Observables o = measure(s, std::tan(0.5), 0.5e-3);
  EXPECT_NEAR(o.gap, 3e-3, 1e-18);
  EXPECT_NEAR(o.porosity_gap, 1 - all / V, 1e-12);
  EXPECT_NEAR(o.porosity_free_particles, 1 - ball(0.3e-3) / V, 1e-12);
  // Gluing a particle moves volume out of the free count only: the free-particle
  // porosity is above the gap porosity by exactly the glued volume over V.
  EXPECT_NEAR(o.porosity_free_particles - o.porosity_gap, (ball(0.5e-3) + ball(0.4e-3)) / V, 1e-12);
}

// The central band [0.5 mm, 2.5 mm] cuts sphere 0 through its centre (half of it inside),
// misses sphere 1 (its lowest point is at 2.2 mm: a cap of height 0.3 mm lies inside) and
// holds all of sphere 2. Cap volume π h² (3r − h) / 3.
TEST(Observables, BandPorosityCountsTheSlicesInsideTheBand) {
  const Scene s = three_spheres();
  const double h = 0.3e-3, r1 = 0.4e-3;
  const double cap = M_PI * h * h * (3 * r1 - h) / 3;
  const double solid = 0.5 * ball(0.5e-3) + cap + ball(0.3e-3);
  const Observables o = measure(s, std::tan(0.5), 0.5e-3);
  EXPECT_NEAR(o.porosity_band, 1 - solid / (2e-3 * 4e-3 * 5e-3), 1e-12);
}

// With nothing glued (as in compaction) the two whole-gap definitions are the same number.
TEST(Observables, FreeParticlePorosityIsTheGapPorosityWhenNothingIsGlued) {
  Scene s = three_spheres();
  for (std::size_t p = 0; p < 3; ++p)
    s.particles.group[p] = static_cast<int>(Group::Free);
  const Observables o = measure(s, std::tan(0.5), 0.5e-3);
  EXPECT_EQ(o.porosity_free_particles, o.porosity_gap);
}
