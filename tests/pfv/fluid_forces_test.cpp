// Fluid forces on the spheres and plates (SI eq. 9, Chareyre et al. 2012).
#include "packings.hpp"
#include "pfv/fluid_forces.hpp"
#include "pfv/pfv_effect.hpp"
#include "pfv/pore_network_builder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace gouge::pfv {
namespace {

MeshFrame frame_of(const Scene& s) {
  return mesh_frame_of(s);
}

// A uniform pressure p (both plates imposed at p, the flow settled) pushes on
// every closed sphere surface equally from all sides: the net force on each
// sphere vanishes to round-off relative to p pi r^2 (1e-9 leaves room for the
// solver's relative residual, ~1e-12 here), and each plate receives p Lx Lz.
TEST(FluidForces, UniformPressureGivesNoNetForce) {
  Scene s = testing::random_packing({});
  s.clock.dt = 1.0;
  FluidParams fp;
  // The double substitution: this checks the force integration to round-off,
  // so the pressure must be uniform to round-off too (the mixed solve's 1e-8
  // backward error would leave a 1e-10 relative ripple).
  fp.mixed_precision_solve = false;
  PfvEffect fluid(fp, s);
  const double p = 1e6;
  fluid.set_plate_pressure(kBottom, p);
  fluid.set_plate_pressure(kTop, p);
  fluid.before_forces(s);
  for (int step = 1; step <= 5; ++step) {
    s.clock.step = step;
    fluid.before_forces(s);
  }
  ASSERT_NEAR(fluid.pressure_stats().min / p, 1.0, 1e-12);
  const auto f = fluid.particle_forces();
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    const double r = s.particles.radius[i];
    EXPECT_LT(f[i].norm(), 1e-9 * p * std::numbers::pi * r * r) << "sphere " << i;
  }
  const double area = s.cell.area();
  EXPECT_NEAR(fluid.plate_forces()[kBottom].y() / (-p * area), 1.0, 1e-9);
  EXPECT_NEAR(fluid.plate_forces()[kTop].y() / (p * area), 1.0, 1e-9);
}

struct GradientForces {
  Vec3 pressure_part = Vec3::Zero();
  Vec3 total = Vec3::Zero();
  double solid_volume = 0;
  double layer = 0;
};

/// Forces of the linear field P = G . x sampled at the power centres (with the
/// periodic jump across the faces for the periodic components of G).
GradientForces forces_of_gradient(const Vec3& g) {
  testing::RandomPackingSpec spec;
  spec.count = 600;
  const Scene s = testing::random_packing(spec);
  const PoreNetwork net = build_pore_network(frame_of(s), {});
  std::vector<double> p(net.cell_count()), drop(net.throat_count());
  for (std::size_t c = 0; c < p.size(); ++c)
    p[c] = g.dot(net.centre[c]);
  throat_pressure_drops(net, p, g, drop);
  const std::size_t n = s.particles.size();
  std::vector<Vec3> f(n), fp(n), fv(n);
  particle_fluid_forces(net, drop, f, fp, fv);
  GradientForces out;
  for (std::size_t i = 0; i < n; ++i) {
    out.pressure_part += fp[i];
    out.total += f[i];
    const double r = s.particles.radius[i];
    out.solid_volume += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  }
  out.layer = layer_volume(net.frame);
  return out;
}

// A uniform gradient G. The total fluid force on the spheres is -V_total G:
// in steady Darcy flow the fluid's momentum balance hands the whole pressure
// drop to the solid (the Archimedes part -V_solid G plus the drag -V_fluid G).
// The scheme gives it exactly (power centres are dual to the facets) up to the
// floors of the fluid areas: 1% is asked.
//
// The pressure part alone (the sphere sections of SI eq. 9 / Chareyre 2012)
// is not the Archimedes force -V_solid G: it samples the pressure at the pore
// centres, a pore radius beyond the sphere surfaces, and comes out ~1.3 times
// larger on random packings, the drag correspondingly smaller; only the sum is
// a law. It must lie between -V_solid G and the total, and along G.
void expect_gradient_laws(const GradientForces& r, const Vec3& g, int axis) {
  const double archimedes = -r.solid_volume * g[axis], whole = -r.layer * g[axis];
  std::printf("axis %d: pressure part %.4g (-V_s G = %.4g), total %.4g (-V G = %.4g)\n", axis,
              r.pressure_part[axis], archimedes, r.total[axis], whole);
  EXPECT_NEAR(r.total[axis] / whole, 1.0, 0.01);
  EXPECT_GT(r.pressure_part[axis] / archimedes, 1.0);
  EXPECT_LT(r.pressure_part[axis] / whole, 1.0);
  for (int k = 0; k < 3; ++k) {
    if (k != axis) {
      EXPECT_LT(std::abs(r.total[k]), 0.01 * std::abs(whole));
    }
  }
}

TEST(FluidForces, UniformGradientAlongTheShearDirection) {
  const Vec3 g(-1e8, 0, 0); // Pa/m
  expect_gradient_laws(forces_of_gradient(g), g, 0);
}

// Across the layer the plates close the domain: the prisms' power centres lie
// on the plate planes, so the spheres receive (P_bottom - P_top) Lx Lz, which
// is again -V_total G.
TEST(FluidForces, UniformGradientAcrossTheLayer) {
  const Vec3 g(0, 1e8, 0); // Pa/m, pressure rising upwards
  expect_gradient_laws(forces_of_gradient(g), g, 1);
}

} // namespace
} // namespace gouge::pfv

namespace gouge::pfv {
namespace {

// The optional viscous shear (SI eq. 9, third term): a rigid translation
// shears no fluid, so it exerts nothing; a simple shear along x (velocity
// rising with y) drags the lower spheres forwards and the upper ones back,
// and as pairwise actions and reactions the forces add up to zero (round-off
// relative to the sum of magnitudes).
TEST(FluidForces, ViscousShearOpposesRelativeSliding) {
  Scene s = testing::random_packing({});
  FluidParams fp;
  fp.viscous_shear = true;
  PfvEffect fluid(fp, s);
  for (Vec3& v : s.particles.velocity)
    v = Vec3(0.3, -0.1, 0.2);
  fluid.add_forces(s);
  for (const Vec3& f : s.particles.force)
    EXPECT_EQ(f.norm(), 0.0);

  const double h = s.gap(), rate = 100.0; // 1/s
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    s.particles.velocity[i] = Vec3(rate * (s.particles.position[i].y() - 0.5 * h), 0, 0);
    s.particles.force[i] = Vec3::Zero();
  }
  fluid.add_forces(s);
  Vec3 total = Vec3::Zero(), lower = Vec3::Zero();
  double magnitude = 0;
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    total += s.particles.force[i];
    magnitude += s.particles.force[i].norm();
    if (s.particles.position[i].y() < 0.5 * h) lower += s.particles.force[i];
  }
  EXPECT_GT(magnitude, 0.0);
  EXPECT_LT(total.norm(), 1e-12 * magnitude);
  EXPECT_GT(lower.x(), 0.1 * magnitude / static_cast<double>(s.particles.size()));
}

} // namespace
} // namespace gouge::pfv
