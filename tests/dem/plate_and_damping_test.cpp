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
  NormalStressServo servo({5e6, 0.5, 0.1}, s);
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

namespace {

// The top plate on a layer that acts as a spring of stiffness K per area (Pa/m) and dilates
// at `dilation` m/s: σ = σ₀ + K (y_free(t) − y), y_free = y₀ + dilation · t. Steps the servo
// and the plate for `steps` of dt; returns the relative stress errors of the last `tail`
// steps' mean and the plate velocity at the end.
struct ServoRun {
  double mean_error = 0, velocity = 0;
};
ServoRun spring_layer(const NormalStressServoParams& p, double K, double dilation, int steps,
                      int tail, double dt) {
  Scene s;
  s.cell.size = Vec3(1e-3, 1e-3, 1e-3);
  s.clock.dt = dt;
  NormalStressServo servo(p, s);
  double y = 0, sum = 0;
  for (int k = 0; k < steps; ++k) {
    const double sigma = p.target_stress + K * (dilation * k * dt - y);
    s.plates[kTop].force = Vec3(0, sigma * s.cell.area(), 0);
    servo.before_integration(s);
    y += s.plates[kTop].velocity.y() * dt;
    if (k >= steps - tail) sum += (sigma - p.target_stress) / p.target_stress;
  }
  return {sum / tail, s.plates[kTop].velocity.y()};
}

} // namespace

// A proportional servo can follow a layer dilating at d only with the error d / gain: on a
// spring layer (K = 5e11 Pa/m, the paper layer's normal stiffness per area; time constant
// σ₀ / (gain K) = 1e-5 s), after 20 time constants the error is d / gain to 1e-6. With the
// integral part (integral_time 1e-4 s: damping ratio sqrt(1e-4 / 1e-5) / 2 = 1.6) the
// integral carries the plate at d and the error is below 1e-5 relative: the mean σ_n
// error of a dilating layer vanishes, which is why the integral is there.
TEST(PlateServo, IntegralPartRemovesTheErrorOfADilatingLayer) {
  const double K = 5e11, d = 0.01, dt = 1e-8;
  const ServoRun p = spring_layer({5e6, 1.0, 1.0, 0}, K, d, 20000, 100, dt);
  EXPECT_NEAR(p.mean_error, d / 1.0, 1e-6);
  EXPECT_NEAR(p.velocity, d, 1e-6);
  const ServoRun pi = spring_layer({5e6, 1.0, 1.0, 1e-4}, K, d, 200000, 100, dt);
  EXPECT_LT(std::abs(pi.mean_error), 1e-5);
  EXPECT_NEAR(pi.velocity, d, 1e-6);
}

// The integral is part of the state: a servo built on a scene that holds a saved integral
// continues from it (a resumed run), and one with integral_time = 0 saves nothing, so
// checkpoints of proportional runs are unchanged.
TEST(PlateServo, IntegralIsSavedAndRestored) {
  Scene s;
  s.cell.size = Vec3(1e-3, 1e-3, 1e-3);
  s.clock.dt = 1e-8;
  s.plates[kTop].force = Vec3(0, 5.05e6 * s.cell.area(), 0);
  NormalStressServo a({5e6, 1.0, 1.0, 1e-4}, s);
  for (int k = 0; k < 10; ++k)
    a.before_integration(s);
  a.save_state(s);
  NormalStressServo b({5e6, 1.0, 1.0, 1e-4}, s);
  a.before_integration(s);
  const double va = s.plates[kTop].velocity.y();
  b.before_integration(s);
  EXPECT_EQ(s.plates[kTop].velocity.y(), va);
  Scene t;
  NormalStressServo c({5e6, 1.0, 1.0, 0}, t);
  c.save_state(t);
  EXPECT_EQ(t.state.count("plate_servo"), 0u);
}

// No wind-up: while the output sits at its cap (a compaction's approach from a loose
// packing, σ_n far below target) the integral does not grow, so when the stress reaches
// its target the plate answers with the proportional part alone, exactly.
TEST(PlateServo, IntegralHeldWhileAtTheCap) {
  Scene s;
  s.cell.size = Vec3(1e-3, 1e-3, 1e-3);
  s.clock.dt = 1e-8;
  NormalStressServo servo({5e6, 1.0, 0.5, 1e-4}, s);
  s.plates[kTop].force = Vec3(0, 1e6 * s.cell.area(), 0); // e = -0.8: at the cap
  for (int k = 0; k < 100000; ++k)
    servo.before_integration(s);
  EXPECT_DOUBLE_EQ(s.plates[kTop].velocity.y(), -0.5);
  s.plates[kTop].force = Vec3(0, 5.01e6 * s.cell.area(), 0); // e = +0.002
  servo.before_integration(s);
  // One step of integral: gain e dt / T_I = 2e-7 m/s on top of gain e = 2e-3 m/s.
  EXPECT_NEAR(s.plates[kTop].velocity.y(), 2e-3 + 2e-7, 1e-12);
}
