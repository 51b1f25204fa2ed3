// Hard cases of the pore fluid (issue 7): the stiffest and softest fluids at the
// paper's time step, degenerate and hidden-sphere packings, spheres crossing the
// periodic faces between remeshes. Each asserts finite values, no energy gain and the
// bound that applies (Dirichlet data only: pressures within the imposed range).
#include "spring_coupling.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gouge::pfv {
namespace {

/// A coupled run must neither gain mechanical energy (the fluid only
/// dissipates; leapfrog's own error is far below 10% over a few hundred steps)
/// nor leave finite pressures.
void expect_stable(Scene s, const FluidParams& fp, int steps) {
  s.clock.dt = testing::paper_time_step(s);
  testing::shake(s, 0.05, 3);
  PfvEffect fluid(fp, s);
  const double e0 = testing::mechanical_energy(s);
  testing::run_coupled(s, fluid, steps);
  const double e1 = testing::mechanical_energy(s);
  const PressureStats st = fluid.pressure_stats();
  std::printf("K_f %.3g: E %.3g -> %.3g J, P in [%.3g, %.3g] Pa, %lld remeshes\n",
              fluid.bulk_modulus(), e0, e1, st.min, st.max,
              static_cast<long long>(fluid.timings().remeshes));
  EXPECT_TRUE(std::isfinite(st.min) && std::isfinite(st.max));
  EXPECT_LT(e1, 1.1 * e0);
  EXPECT_GT(fluid.timings().remeshes, 1);
}

// Catches: an explicit or badly scaled compressibility term, which with water's
// K_f = 2.2e9 Pa makes the pressure oscillate and feed energy into the spheres.
TEST(FluidHardCases, WaterAtThePaperTimeStepIsStable) {
  FluidParams fp;
  fp.remesh_interval = 100;
  expect_stable(testing::random_packing({}), fp, 200);
}

// Partial saturation S_r = 0.9: K_f from SI eq. 5, about 1e6 Pa, the softest fluid.
// Catches: a wrong eq. 5 (checked against its closed form) or a scheme that loses
// stability when the fluid is 2000 times softer than water.
TEST(FluidHardCases, VerySoftAirWaterMixtureIsStable) {
  FluidParams fp;
  fp.saturation = 0.9;
  fp.remesh_interval = 100;
  EXPECT_NEAR(fluid_bulk_modulus(fp), 1.0 / (0.9 / 2.2e9 + 0.1 / 1e5), 1e-6);
  expect_stable(testing::random_packing({}), fp, 200);
}

// A cubic lattice of touching spheres: every cell degenerate (8 cospherical points,
// coplanar faces, flat tetrahedra). Catches: inexact predicates or a geometry that
// divides by a zero cell volume or facet area.
TEST(FluidHardCases, CubicLatticeIsStable) {
  FluidParams fp;
  fp.remesh_interval = 50;
  expect_stable(testing::cubic_lattice(5, 5, 5, 0.5005e-4, 1e-4), fp, 200);
}

// A rigid translation along x moves every sphere across the periodic faces,
// several times between and across remeshes: no cell changes volume, so the
// closed fluid's pressure stays at round-off level (1 Pa would be a volumetric
// strain of 1e-9 with water).
// Catches: ghost cells mapped to the wrong real cell, or volumes computed from wrapped
// positions without the minimum image, when spheres cross the faces between remeshes.
TEST(FluidHardCases, SpheresCrossingThePeriodicFacesChangeNoPressure) {
  Scene s = testing::random_packing({});
  s.clock.dt = 1e-6;
  FluidParams fp;
  fp.remesh_interval = 40;
  PfvEffect fluid(fp, s);
  const double step = 0.013 * s.cell.size.x();
  int wrapped = 0;
  for (int i = 0; i < 150; ++i) {
    fluid.before_forces(s);
    for (Vec3& x : s.particles.position) {
      const Vec3 moved = s.cell.wrap(x + Vec3(step, 0, 0.3 * step));
      wrapped += moved.x() < x.x();
      x = moved;
    }
    ++s.clock.step;
  }
  const PressureStats st = fluid.pressure_stats();
  std::printf("P in [%.3g, %.3g] Pa after %d wraps and %lld remeshes\n", st.min, st.max, wrapped,
              static_cast<long long>(fluid.timings().remeshes));
  EXPECT_GT(wrapped, static_cast<int>(s.particles.size()));
  EXPECT_GT(fluid.timings().remeshes, 2);
  EXPECT_LT(std::max(std::abs(st.min), std::abs(st.max)), 1.0);
}

// A sphere whose centre lies deep inside a bigger neighbour's power sphere is hidden in
// the regular triangulation (it is no vertex). Small spheres pushed into every fourth
// lattice sphere: the network must still build, and with Dirichlet data only
// (bottom 1e5 Pa, top 0) every pressure stays within the imposed range (an M-matrix:
// each new pressure is a weighted mean of old and imposed ones; 1e-9 for round-off).
// Catches: a hidden sphere treated as an error or indexed as a vertex.
TEST(FluidHardCases, HiddenSpheresAreNoErrorAndPressuresStayInRange) {
  const double r = 0.5005e-4, a = 1e-4;
  Scene s = testing::cubic_lattice(5, 5, 5, r, a);
  const std::size_t big = s.particles.size();
  std::size_t hidden = 0;
  for (std::size_t i = 0; i < big; i += 4, ++hidden) {
    const std::size_t k = s.particles.size();
    s.particles.resize(k + 1);
    const double rs = 0.25 * r; // centre 0.3 r from the big centre: power -0.9 r^2 < -rs^2
    s.particles.id[k] = static_cast<std::int64_t>(k);
    s.particles.radius[k] = rs;
    s.particles.mass[k] = 2600.0 * 4.0 / 3.0 * M_PI * rs * rs * rs;
    s.particles.inertia[k] = 0.4 * s.particles.mass[k] * rs * rs;
    s.particles.position[k] = s.particles.position[i] + Vec3(0.3 * r, 0.1 * r, 0);
  }
  s.clock.dt = testing::paper_time_step(s);
  FluidParams fp;
  PfvEffect fluid(fp, s);
  fluid.set_plate_pressure(kBottom, 1e5);
  fluid.set_plate_pressure(kTop, 0.0);
  for (int step = 1; step <= 20; ++step) {
    s.clock.step = step;
    fluid.before_forces(s);
    const PressureStats st = fluid.pressure_stats();
    ASSERT_TRUE(std::isfinite(st.min) && std::isfinite(st.max));
    EXPECT_GE(st.min, -1e-9 * 1e5);
    EXPECT_LE(st.max, 1e5 * (1 + 1e-9));
  }
  fluid.add_forces(s);
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    ASSERT_TRUE(s.particles.force[i].allFinite()) << "sphere " << i;
  std::printf("%zu hidden spheres among %zu, %zu pore cells\n", hidden, s.particles.size(),
              fluid.cell_count());
  EXPECT_GT(hidden, 20u);
}

} // namespace
} // namespace gouge::pfv
