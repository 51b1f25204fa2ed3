// The pfv effect coupled to a bare spring DEM: restarts and thread counts give
// bit-identical results. (Its hard cases are in tests/stability.)
#include "spring_coupling.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <omp.h>

namespace gouge::pfv {
namespace {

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
  s.clock.dt = testing::paper_time_step(s);
  testing::shake(s, 0.05, 5);
  return s;
}

Outcome straight_run(int steps, int count = 400) {
  Scene s = restart_scene(count);
  PfvEffect fluid(restart_params(), s);
  fluid.set_plate_pressure(kBottom, 2e5);
  testing::run_coupled(s, fluid, steps);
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
    testing::run_coupled(s, fluid, 37);
    fluid.save_state(s);
  }
  Scene copy = s; // what a checkpoint round trip keeps
  PfvEffect resumed(restart_params(), copy);
  resumed.set_plate_pressure(kBottom, 2e5);
  testing::run_coupled(copy, resumed, 80 - 37);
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
