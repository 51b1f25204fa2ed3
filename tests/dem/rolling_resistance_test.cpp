// The rolling resistance part "elastic_plastic" (contact/rolling_elastic_plastic.hpp, after
// YADE's CohFrictPhys moment law): on two spheres in pure rolling (opposite equal spins, so
// the contact point does not slip and the tangential part adds nothing), the moment M_r
// follows the elastic branch M_r = −k_r θ with k_r = α_r k_s r_i r_j up to the cap
// η_r min(r_i, r_j) F_n, and acts as M_r on j and −M_r on i. The spins are prescribed and
// the spheres do not move, so θ is exactly the sum of the steps' rotations.
#include "dem/contact_effect.hpp"
#include "two_sphere_scene.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace gouge;
using gouge::testing::two_spheres;

namespace {
constexpr double kR = 5e-5, kDelta = 2e-7, kE = 1e9, kRatio = 0.25, kDt = 1e-7;
constexpr double kAlpha = 1.0, kEta = 0.1;
constexpr double kSpin = 100; // rad/s of j relative to i: Δθ = 1e-5 rad a step

ContactEffectParams rolling_law(const char* rolling) {
  ContactEffectParams p;
  p.law.contact_modulus = kE;
  p.law.stiffness_ratio = kRatio;
  p.law.rolling = rolling;
  p.law.rolling_stiffness_factor = kAlpha;
  p.law.rolling_friction_coefficient = kEta;
  return p;
}

/// Two equal spheres overlapping by kDelta along x.
Scene pair() {
  const Vec3 x1(5e-3, 5e-3, 5e-3);
  Scene s = two_spheres(kR, kR, x1, x1 + Vec3(2 * kR - kDelta, 0, 0));
  s.clock.dt = kDt;
  return s;
}

double kn() {
  return kE * kR;
} // 2 E r r / (2 r)
double kr() {
  return kAlpha * kRatio * kn() * kR * kR;
}
double cap() {
  return kEta * kR * kn() * kDelta;
}

/// One step with j spinning at +w/2 and i at −w/2 about z (pure rolling, relative spin w
/// about z); returns M_r's z component.
double step(ContactEffect& c, Scene& s, double w) {
  s.particles.angular_velocity[0] = Vec3(0, 0, -0.5 * w);
  s.particles.angular_velocity[1] = Vec3(0, 0, 0.5 * w);
  c.before_forces(s);
  c.set_forces(s); // as the step loop: the contacts set every force and torque
  const Vec3 m = c.engine().rolling_moments().at(0);
  // The moment about z only, and what the bodies receive: no slip, so no shear force and
  // the torques are the rolling moment's alone (exactly: the shear increment is zero).
  EXPECT_EQ(m.x(), 0.0);
  EXPECT_EQ(m.y(), 0.0);
  EXPECT_EQ(s.contacts.at(0).shear_force.norm(), 0.0);
  EXPECT_EQ(s.particles.torque[1], m);
  EXPECT_EQ(s.particles.torque[0], -m);
  return m.z();
}
} // namespace

// Elastic branch: after n steps M_r = −k_r n Δθ. The sum of n equal increments carries
// about n · eps of relative round-off: 1e-12 relative for n = 100.
TEST(RollingResistance, ElasticBranchHasSlopeKr) {
  Scene s = pair();
  ContactEffect c(rolling_law("elastic_plastic"), s);
  const int n = 100; // θ = 1e-3 rad, below θ_y = cap / k_r = 1.6e-3 rad
  ASSERT_LT(n * kSpin * kDt, cap() / kr());
  double m = 0;
  for (int k = 0; k < n; ++k)
    m = step(c, s, kSpin);
  EXPECT_NEAR(m, -kr() * n * kSpin * kDt, 1e-12 * kr() * n * kSpin * kDt);
}

// Plastic branch: past θ_y the moment stays on the cap η_r r F_n (a rescaling onto it, to
// the round-off of F_n = k_n δ: δ is the difference of nearly equal lengths, positions
// ~5e-3 m and δ = 2e-7 m, so about eps · 5e-3 / 2e-7 ≈ 6e-12 relative: 1e-9), and a reversal
// unloads elastically from the cap with slope k_r (1e-9 of the cap, as on it).
TEST(RollingResistance, CapHoldsTheMomentAtEtaRFn) {
  Scene s = pair();
  ContactEffect c(rolling_law("elastic_plastic"), s);
  double m = 0;
  for (int k = 0; k < 400; ++k) { // θ = 4e-3 rad = 2.5 θ_y
    m = step(c, s, kSpin);
    if (k >= 200) {
      ASSERT_NEAR(m, -cap(), 1e-9 * cap()) << "step " << k;
    }
  }
  const int back = 50;
  for (int k = 0; k < back; ++k)
    m = step(c, s, -kSpin);
  EXPECT_NEAR(m, -cap() + kr() * back * kSpin * kDt, 1e-9 * cap());
}

// Energy on the rolling pair: the work done on the contact, W = −Σ ½ (M_{n−1} + M_n) Δθ_n
// (the trapezoid rule, exact for a linear spring), equals the stored elastic energy
// M_r² / (2 k_r) on the elastic branch, so a load and unload back to θ = 0 returns all of
// it (W = 0 to round-off, 1e-9 of the peak energy). Loaded to 3 θ_y and back to 0 it
// dissipates 3 cap θ_y (2 on the way out, 1 on the way back, where the moment passes from
// −cap to +cap over 2 θ_y) and ends storing cap θ_y / 2; each of the two steps that cross
// onto the cap is off the ideal corner by at most cap Δθ, the tolerance.
TEST(RollingResistance, ElasticRollingReturnsEnergyPlasticDissipates) {
  const double dtheta = kSpin * kDt, theta_y = cap() / kr();
  auto cycle = [&](int out) {
    Scene s = pair();
    ContactEffect c(rolling_law("elastic_plastic"), s);
    double work = 0, m = 0;
    for (int k = 0; k < 2 * out; ++k) {
      const double w = k < out ? kSpin : -kSpin;
      const double next = step(c, s, w);
      work -= 0.5 * (m + next) * (w * kDt);
      m = next;
    }
    return std::pair{work, m};
  };
  const int elastic = 120; // 0.75 θ_y out and back
  const auto [w_elastic, m_elastic] = cycle(elastic);
  const double peak = 0.5 * kr() * std::pow(elastic * dtheta, 2);
  EXPECT_NEAR(m_elastic, 0, 1e-9 * cap());
  EXPECT_NEAR(w_elastic, 0, 1e-9 * peak);
  const int plastic = static_cast<int>(std::lround(3 * theta_y / dtheta));
  const auto [w_plastic, m_plastic] = cycle(plastic);
  const double stored = m_plastic * m_plastic / (2 * kr());
  EXPECT_NEAR(m_plastic, cap(), 1e-9 * cap()) << "ends on the cap, reversed";
  EXPECT_NEAR(w_plastic - stored, 3 * cap() * theta_y, 2 * cap() * dtheta);
}

// "none" adds no moment and keeps no history: the same pure rolling meets no resistance.
TEST(RollingResistance, NoneResistsNothing) {
  Scene s = pair();
  ContactEffect c(rolling_law("none"), s);
  for (int k = 0; k < 10; ++k) {
    s.particles.angular_velocity[0] = Vec3(0, 0, -0.5 * kSpin);
    s.particles.angular_velocity[1] = Vec3(0, 0, 0.5 * kSpin);
    c.before_forces(s);
    c.set_forces(s);
  }
  EXPECT_TRUE(c.engine().rolling_moments().empty());
  EXPECT_EQ(s.particles.torque[0].norm(), 0.0);
  EXPECT_EQ(s.particles.torque[1].norm(), 0.0);
}
