// Contact law of docs/design.md §2.1 (linear normal, incremental tangential with frame
// rotation, Coulomb cap) checked on two spheres.
#include "dem/contact_effect.hpp"
#include "dem/linear_coulomb_contact.hpp"
#include "effects/simulation.hpp"
#include "two_sphere_scene.hpp"

#include <gtest/gtest.h>

using namespace gouge;
using gouge::testing::two_spheres;

namespace {
ContactEffectParams law(double E = 1e9, double ratio = 0.25, double phi = 0.5236) {
  ContactEffectParams p;
  p.law = {E, ratio, phi};
  return p;
}
void forces(ContactEffect& c, Scene& s) {
  for (auto& f : s.particles.force)
    f.setZero();
  for (auto& t : s.particles.torque)
    t.setZero();
  c.before_forces(s);
  c.add_forces(s);
}
} // namespace

// F_n = k_n δ with k_n = 2 E r1 r2 / (r1 + r2), along the line of centres, equal and
// opposite. δ is the difference of nearly equal lengths (positions ~5e-3 m, δ = 1e-7 m),
// so it carries a relative round-off of about eps · 5e-3 / 1e-7 ≈ 1e-11: 1e-9 relative.
TEST(LinearContact, NormalForceMatchesFormula) {
  const double r1 = 5e-5, r2 = 3e-5, delta = 1e-7, E = 1e9;
  const Vec3 dir = Vec3(1, 2, -0.5).normalized();
  const Vec3 x1(5e-3, 5e-3, 5e-3);
  Scene s = two_spheres(r1, r2, x1, x1 + (r1 + r2 - delta) * dir);
  s.clock.dt = 1e-9;
  ContactEffect c(law(E), s);
  forces(c, s);
  const double kn = 2 * E * r1 * r2 / (r1 + r2);
  ASSERT_EQ(s.contacts.size(), 1u);
  EXPECT_TRUE(s.contacts[0].touching());
  EXPECT_NEAR(s.contacts[0].normal_force, kn * delta, 1e-9 * kn * delta);
  EXPECT_NEAR((s.particles.force[1] - kn * delta * dir).norm(), 0, 1e-9 * kn * delta);
  EXPECT_NEAR((s.particles.force[0] + s.particles.force[1]).norm(), 0, 1e-12 * kn * delta);
  // Separated by a hair: no force, no tension.
  s.particles.position[1] = x1 + (r1 + r2 + 1e-9) * dir;
  forces(c, s);
  EXPECT_FALSE(s.contacts[0].touching());
  EXPECT_EQ(s.particles.force[1].norm(), 0.0);
}

// Constant tangential sliding velocity v: |F_t| = k_s v dt · steps until it reaches
// F_n tan φ, then stays exactly on the cap (sliding). Linear accumulation of exact
// increments: 1e-9 relative; on the cap |F_t| is a rescaling to the stored F_n tan φ:
// 1e-12 relative (and F_n itself is k_n δ to the δ round-off, 1e-9).
TEST(LinearContact, TangentialLoadingReachesCoulombCapAndSlides) {
  const double r = 5e-5, delta = 2e-7, E = 1e9, ratio = 0.25, phi = 0.5236, dt = 1e-8;
  const Vec3 x1(5e-3, 5e-3, 5e-3);
  Scene s = two_spheres(r, r, x1, x1 + Vec3(2 * r - delta, 0, 0));
  s.clock.dt = dt;
  const double v = 0.01; // m/s along z
  s.particles.velocity[1] = Vec3(0, 0, v);
  ContactEffect c(law(E, ratio, phi), s);
  const double kn = E * r, ks = ratio * kn, cap = kn * delta * std::tan(phi);
  const int steps_to_cap = static_cast<int>(cap / (ks * v * dt));
  for (int k = 1; k <= steps_to_cap + 50; ++k) {
    forces(c, s);
    const Contact& ct = s.contacts[0];
    if (k < steps_to_cap) {
      ASSERT_NEAR(ct.shear_force.norm(), ks * v * dt * k, 1e-9 * ks * v * dt * k) << "step " << k;
      EXPECT_LT(ct.shear_force.z(), 0); // opposes j's motion
      EXPECT_FALSE(is_sliding(ct, c.tan_friction()));
    } else if (k > steps_to_cap + 1) {
      const double on_cap = ct.normal_force * c.tan_friction();
      ASSERT_NEAR(ct.shear_force.norm(), on_cap, 1e-12 * on_cap) << "step " << k;
      ASSERT_NEAR(on_cap, cap, 1e-9 * cap);
      EXPECT_TRUE(is_sliding(ct, c.tan_friction()));
    }
  }
}

// A contact carried through a rigid rotation of the pair (positions, velocities and spins
// of one rigid body, all at the same instant) has no relative motion: |F_t| must be
// unchanged (objectivity), and the stored F_t must turn with the pair. The frame rotation
// keeps the magnitude by construction; what remains is round-off in the rigid positions
// (~eps·|x| per step, seen as a tiny relative velocity) summed over 1.6e4 steps: 1e-9
// relative. Its direction error is third order in the step angle per step (1e-3 of |F_t|
// is generous for 1.6e4 steps of 1e-4 rad).
TEST(LinearContact, RigidRotationKeepsShearMagnitude) {
  const double r = 5e-5, delta = 2e-7, dt = 1e-8;
  const Vec3 centre(5e-3, 5e-3, 5e-3);
  const Vec3 half(r - 0.5 * delta, 0, 0);
  Scene s = two_spheres(r, r, centre - half, centre + half);
  s.clock.dt = dt;
  ContactEffect c(law(), s);
  s.particles.velocity[1] = Vec3(0, 0.01, 0.004); // preload a shear force, below the cap
  for (int k = 0; k < 20; ++k)
    forces(c, s);
  const Vec3 ft0 = s.contacts[0].shear_force;
  ASSERT_GT(ft0.norm(), 0);
  ASSERT_FALSE(is_sliding(s.contacts[0], c.tan_friction()));

  const Vec3 axis = Vec3(0.3, 0.2, 1).normalized();
  const double omega = 1e4; // rad/s
  const int steps = static_cast<int>(std::round(0.5 * M_PI / (omega * dt)));
  for (int k = 1; k <= steps; ++k) {
    // Mid-step velocities of the rigid motion, then positions at the end of the step.
    const Eigen::AngleAxisd turn(omega * dt * k, axis);
    for (int p = 0; p < 2; ++p) {
      const Vec3 arm0 = p == 0 ? Vec3(-half) : half;
      s.particles.velocity[p] = (omega * axis).cross(turn * arm0);
      s.particles.angular_velocity[p] = omega * axis;
      s.particles.position[p] = centre + turn * arm0;
    }
    forces(c, s);
  }
  const Vec3 ft = s.contacts[0].shear_force;
  EXPECT_NEAR(ft.norm(), ft0.norm(), 1e-9 * ft0.norm());
  const Vec3 expected = Eigen::AngleAxisd(omega * dt * steps, axis) * ft0;
  EXPECT_LT((ft - expected).norm(), 1e-3 * ft0.norm());
}

// Head-on collision of two equal spheres, no damping, no friction at play: the linear
// spring is conservative, so the restitution coefficient is 1. Leapfrog's error on the
// rebound speed comes from the contact starting and ending between steps, O((dt/T)²)
// with T the contact duration; at dt = T/20000 it is far below 1e-6.
TEST(LinearContact, HeadOnElasticCollisionConservesKineticEnergy) {
  const double r = 5e-5, v = 0.1;
  const Vec3 c(5e-3, 5e-3, 5e-3);
  Scene s = two_spheres(r, r, c - Vec3(r + 1e-8, 0, 0), c + Vec3(r + 1e-8, 0, 0));
  s.particles.velocity[0] = Vec3(v, 0, 0);
  s.particles.velocity[1] = Vec3(-v, 0, 0);
  const double m = s.particles.mass[0], k = 1e9 * r;
  const double duration = M_PI * std::sqrt(0.5 * m / k);
  s.clock.dt = duration / 20000;
  std::vector<std::unique_ptr<Effect>> effects;
  effects.push_back(std::make_unique<ContactEffect>(law(), s));
  Simulation sim(s, std::move(effects));
  const double before = 2 * 0.5 * m * v * v;
  bool touched = false;
  for (int step = 0; step < 200000; ++step) {
    sim.step();
    const bool touching = !s.contacts.empty() && s.contacts[0].touching();
    touched = touched || touching;
    if (touched && !touching) break;
  }
  ASSERT_TRUE(touched);
  const double after =
      0.5 * m * (s.particles.velocity[0].squaredNorm() + s.particles.velocity[1].squaredNorm());
  EXPECT_NEAR(after / before, 1.0, 1e-6);
  EXPECT_LT(s.particles.velocity[0].x(), 0); // bounced back
}

// A touching pair translated rigidly across x = Lx keeps its contact (minimum image):
// the overlap, and so F_n, is unchanged (round-off of the wrapped positions, 1e-6 of F_n
// since positions near L lose ~1e-16 L absolute against a 1e-7 m overlap), and the
// stored shear force survives the neighbour-list rebuilds the crossing causes.
TEST(LinearContact, ContactPersistsAcrossPeriodicBoundary) {
  const double r = 5e-5, delta = 2e-7, L = 1e-3;
  Scene s = two_spheres(r, r, Vec3(L - 3 * r, 5e-4, 5e-4),
                        Vec3(L - 3 * r + (2 * r - delta), 5e-4, 5e-4), L);
  s.plates[kBottom].position.y() = -1;
  s.plates[kTop].position.y() = 2;
  s.clock.dt = 1e-8;
  ContactEffect c(law(), s);
  s.particles.velocity[1] = Vec3(0, 0, 0.01);
  for (int k = 0; k < 10; ++k)
    forces(c, s); // preload shear along z
  const Vec3 ft0 = s.contacts[0].shear_force;
  const double fn0 = s.contacts[0].normal_force;
  // Rigid translation along +x by 4 r in 400 steps (no relative motion).
  const Vec3 step(4 * r / 400, 0, 0);
  for (int k = 0; k < 400; ++k) {
    for (int p = 0; p < 2; ++p) {
      s.particles.velocity[p] = step / s.clock.dt;
      s.particles.position[p] = s.cell.wrap(s.particles.position[p] + step);
    }
    forces(c, s);
    ASSERT_EQ(std::count_if(s.contacts.begin(), s.contacts.end(),
                            [](const Contact& x) { return x.touching(); }),
              1)
        << "step " << k;
  }
  EXPECT_LT(s.particles.position[0].x(), 2 * r); // both have crossed the face x = L
  EXPECT_LT(s.particles.position[1].x(), 4 * r);
  const auto it = std::find_if(s.contacts.begin(), s.contacts.end(),
                               [](const Contact& x) { return x.touching(); });
  EXPECT_NEAR(it->normal_force, fn0, 1e-6 * fn0);
  EXPECT_NEAR((it->shear_force - ft0).norm(), 0, 1e-6 * ft0.norm());
  EXPECT_NEAR((s.particles.force[1] + s.particles.force[0]).norm(), 0, 1e-9 * fn0);
}
