// Particle-plate contacts, glued particles, local damping and the servo.
#include "dem/contact_effect.hpp"
#include "dem/leapfrog.hpp"
#include "dem/local_damping.hpp"
#include "dem/plate_control.hpp"
#include "effects/simulation.hpp"
#include "two_sphere_scene.hpp"

#include <gtest/gtest.h>

using namespace gouge;
using gouge::testing::two_spheres;

// A sphere pressed by δ into the bottom plate feels k_n δ with k_n = E r (the plate
// acts as a sphere of the same radius, as in YADE), and the plate feels the opposite
// force: momentum is exchanged exactly (round-off, 1e-12).
TEST(PlateContact, SpherePressedIntoPlate) {
  const double r = 5e-5, delta = 1e-7, E = 1e9;
  Scene s = two_spheres(r, r, Vec3(1e-3, r - delta, 1e-3), Vec3(5e-3, 5e-3, 5e-3));
  s.plates[kBottom].position.y() = 0;
  s.clock.dt = 1e-9;
  ContactEffectParams p;
  p.law = {E, 0.25, 0.5};
  ContactEffect c(p, s);
  c.before_forces(s);
  c.add_forces(s);
  EXPECT_NEAR(s.particles.force[0].y(), E * r * delta, 1e-12 * E * r * delta);
  EXPECT_NEAR((s.plates[kBottom].force + s.particles.force[0]).norm(), 0, 1e-12 * E * r * delta);
}

// Glued particles move rigidly with their plate: after any number of steps their
// displacement equals the plate's (same arithmetic on the same velocity: 1e-15 of the
// path), and they do not rotate.
TEST(PlateContact, GluedParticlesMoveWithTheirPlate) {
  Scene s = two_spheres(5e-5, 5e-5, Vec3(1e-3, 1e-3, 1e-3), Vec3(3e-3, 3e-3, 3e-3));
  s.particles.group[0] = static_cast<int>(Group::TopPlate);
  s.particles.force[0] = Vec3(1, 2, 3); // must be ignored for motion
  s.plates[kTop].velocity = Vec3(0.02, -0.001, 0);
  s.clock.dt = 1e-8;
  const Vec3 x0 = s.particles.position[0];
  const Vec3 plate0 = s.plates[kTop].position;
  for (int k = 0; k < 1000; ++k)
    integrate_leapfrog(s);
  const Vec3 moved = s.cell.shortest(s.particles.position[0] - x0);
  EXPECT_NEAR((moved - (s.plates[kTop].position - plate0)).norm(), 0, 1e-15);
  EXPECT_EQ(s.particles.angular_velocity[0].norm(), 0.0);
  EXPECT_EQ(s.particles.rotation[0].norm(), 0.0);
}

// Cundall damping scales each component by (1 - λ sgn(F v)): a force along the velocity
// is reduced, one against it increased, by the exact factor.
TEST(LocalDamping, ScalesComponentsBySignOfPower) {
  Scene s = two_spheres(5e-5, 5e-5, Vec3(1e-3, 1e-3, 1e-3), Vec3(3e-3, 3e-3, 3e-3));
  s.particles.velocity[0] = Vec3(1, -1, 0);
  s.particles.force[0] = Vec3(2, 2, 2);
  LocalDamping d({0.3});
  d.before_integration(s);
  EXPECT_DOUBLE_EQ(s.particles.force[0].x(), 2 * 0.7);
  EXPECT_DOUBLE_EQ(s.particles.force[0].y(), 2 * 1.3);
  EXPECT_DOUBLE_EQ(s.particles.force[0].z(), 2.0);
}

// The normal-stress servo moves the top plate up when σ_n is above target, down when
// below, proportionally, and never faster than the cap.
TEST(PlateServo, VelocityFollowsStressError) {
  Scene s;
  s.cell.size = Vec3(1e-3, 1e-3, 1e-3);
  NormalStressServo servo({5e6, 0.5, 0.1});
  s.plates[kTop].force = Vec3(0, 6e6 * s.cell.area(), 0);
  servo.before_integration(s);
  EXPECT_NEAR(s.plates[kTop].velocity.y(), 0.1, 1e-15); // 0.5 * 0.2 = 0.1, at the cap
  s.plates[kTop].force = Vec3(0, 4.9e6 * s.cell.area(), 0);
  servo.before_integration(s);
  EXPECT_NEAR(s.plates[kTop].velocity.y(), -0.01, 1e-12);
  s.plates[kTop].force.setZero();
  servo.before_integration(s);
  EXPECT_DOUBLE_EQ(s.plates[kTop].velocity.y(), -0.1);
}
