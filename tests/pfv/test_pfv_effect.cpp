// The pfv effect coupled to a bare spring DEM: hard cases stay bounded,
// restarts and thread counts give bit-identical results.
#include "packings.hpp"
#include "pfv/pfv_effect.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <omp.h>

#include "core/random.hpp"

namespace gouge::pfv {
namespace {

constexpr double kModulus = 1e9; // Pa, the paper's contact modulus

double paper_time_step(const Scene& s) {
  double rmin = 1;
  for (double r : s.particles.radius)
    rmin = std::min(rmin, r);
  return 0.5 * rmin * std::sqrt(2600 / kModulus);
}

void shake(Scene& s, double speed, std::uint64_t seed) {
  Random rng(seed);
  for (Vec3& v : s.particles.velocity)
    v = speed * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
}

/// Kinetic plus spring energy.
double mechanical_energy(const Scene& s) {
  double e = 0;
  const auto& P = s.particles;
  for (std::size_t i = 0; i < P.size(); ++i) {
    e += 0.5 * P.mass[i] * P.velocity[i].squaredNorm();
    for (std::size_t j = i + 1; j < P.size(); ++j) {
      const double d = s.cell.shortest(P.position[j] - P.position[i]).norm();
      const double ov = P.radius[i] + P.radius[j] - d;
      if (ov > 0)
        e += 0.5 * 2 * kModulus * P.radius[i] * P.radius[j] / (P.radius[i] + P.radius[j]) * ov * ov;
    }
    for (int k = 0; k < 2; ++k) {
      const double h = k == kBottom ? P.position[i].y() - s.plates[k].position.y()
                                    : s.plates[k].position.y() - P.position[i].y();
      const double ov = P.radius[i] - h;
      if (ov > 0) e += 0.5 * 2 * kModulus * P.radius[i] * ov * ov;
    }
  }
  return e;
}

void run(Scene& s, PfvEffect& fluid, int steps) {
  for (int i = 0; i < steps; ++i) {
    fluid.before_forces(s);
    testing::add_spring_forces(s, kModulus);
    fluid.add_forces(s);
    testing::leapfrog(s);
  }
}

/// A coupled run must neither gain mechanical energy (the fluid only
/// dissipates; leapfrog's own error is far below 10% over a few hundred steps)
/// nor leave finite pressures.
void expect_stable(Scene s, const FluidParams& fp, int steps) {
  s.clock.dt = paper_time_step(s);
  shake(s, 0.05, 3);
  PfvEffect fluid(fp, s);
  const double e0 = mechanical_energy(s);
  run(s, fluid, steps);
  const double e1 = mechanical_energy(s);
  const PressureStats st = fluid.pressure_stats();
  std::printf("K_f %.3g: E %.3g -> %.3g J, P in [%.3g, %.3g] Pa, %lld remeshes\n",
              fluid.bulk_modulus(), e0, e1, st.min, st.max,
              static_cast<long long>(fluid.timings().remeshes));
  EXPECT_TRUE(std::isfinite(st.min) && std::isfinite(st.max));
  EXPECT_LT(e1, 1.1 * e0);
  EXPECT_GT(fluid.timings().remeshes, 1);
}

// Water (K_f = 2.2e9 Pa) at the paper's time step 0.5 r_min sqrt(rho / E).
TEST(PfvEffect, WaterAtThePaperTimeStepIsStable) {
  FluidParams fp;
  fp.remesh_interval = 100;
  expect_stable(testing::random_packing({}), fp, 200);
}

// Partial saturation S_r = 0.9: K_f from SI eq. 5, about 1e6 Pa.
TEST(PfvEffect, AirWaterMixtureIsStable) {
  FluidParams fp;
  fp.saturation = 0.9;
  fp.remesh_interval = 100;
  EXPECT_NEAR(fluid_bulk_modulus(fp), 1.0 / (0.9 / 2.2e9 + 0.1 / 1e5), 1e-6);
  expect_stable(testing::random_packing({}), fp, 200);
}

// A cubic lattice of touching spheres: every cell degenerate (cospherical).
TEST(PfvEffect, CubicLatticeIsStable) {
  FluidParams fp;
  fp.remesh_interval = 50;
  expect_stable(testing::cubic_lattice(5, 5, 5, 0.5005e-4, 1e-4), fp, 200);
}

// A rigid translation along x moves every sphere across the periodic faces,
// several times between and across remeshes: no cell changes volume, so the
// closed fluid's pressure stays at round-off level (1 Pa would be a volumetric
// strain of 1e-9 with water).
TEST(PfvEffect, SpheresCrossingThePeriodicFacesChangeNoPressure) {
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

struct Outcome {
  std::vector<double> pressure;
  std::vector<Vec3> position;
};

FluidParams restart_params() {
  FluidParams fp;
  fp.remesh_interval = 25;
  fp.solve_interval = 2;
  return fp;
}

Scene restart_scene(int count) {
  testing::RandomPackingSpec spec;
  spec.count = count;
  Scene s = testing::random_packing(spec);
  s.clock.dt = paper_time_step(s);
  shake(s, 0.05, 5);
  return s;
}

Outcome straight_run(int steps, int count = 400) {
  Scene s = restart_scene(count);
  PfvEffect fluid(restart_params(), s);
  fluid.set_plate_pressure(kBottom, 2e5);
  run(s, fluid, steps);
  return {std::vector<double>(fluid.pressure().begin(), fluid.pressure().end()),
          s.particles.position};
}

// A run stopped at any step, its state saved into scene.state["fluid"] and a
// new effect built from it, continues bit-identically (the saved reference
// positions rebuild the same mesh; pressures, volumes and clocks are saved).
TEST(PfvEffect, RestartContinuesBitIdentically) {
  const Outcome a = straight_run(80);
  Scene s = restart_scene(400);
  {
    PfvEffect fluid(restart_params(), s);
    fluid.set_plate_pressure(kBottom, 2e5);
    run(s, fluid, 37);
    fluid.save_state(s);
  }
  Scene copy = s; // what a checkpoint round trip keeps
  PfvEffect resumed(restart_params(), copy);
  resumed.set_plate_pressure(kBottom, 2e5);
  run(copy, resumed, 80 - 37);
  ASSERT_EQ(resumed.pressure().size(), a.pressure.size());
  for (std::size_t c = 0; c < a.pressure.size(); ++c)
    ASSERT_EQ(resumed.pressure()[c], a.pressure[c]) << "cell " << c;
  for (std::size_t i = 0; i < a.position.size(); ++i)
    ASSERT_EQ(copy.particles.position[i], a.position[i]) << "particle " << i;
}

// Parallel loops write per cell, per throat or per particle and gather in a
// fixed order: 1 and 2 threads give the same bits. (1000 spheres: the cell and
// throat loops are above the threading policy's minimum and run in parallel.)
TEST(PfvEffect, OneAndTwoThreadsGiveTheSameBits) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(1);
  const Outcome one = straight_run(40, 1000);
  omp_set_num_threads(2);
  const Outcome two = straight_run(40, 1000);
  omp_set_num_threads(before);
  ASSERT_EQ(one.pressure.size(), two.pressure.size());
  for (std::size_t c = 0; c < one.pressure.size(); ++c)
    ASSERT_EQ(one.pressure[c], two.pressure[c]);
  for (std::size_t i = 0; i < one.position.size(); ++i)
    ASSERT_EQ(one.position[i], two.position[i]);
}

} // namespace
} // namespace gouge::pfv
