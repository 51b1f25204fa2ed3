// The pfv effect coupled to a bare spring DEM: restarts and thread counts give
// bit-identical results. (Its hard cases are in tests/stability.)
#include "core/errors.hpp"
#include "spring_coupling.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <omp.h>
#include <string>

namespace gouge::pfv {
namespace {

struct Outcome {
  std::vector<double> pressure;
  std::vector<Vec3> position;
  PfvTimings timings;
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

/// restart_params() with the new mesh switched to 7 steps after each trigger.
FluidParams lagged_params() {
  FluidParams fp = restart_params();
  fp.remesh_lag = 7;
  return fp;
}

Outcome straight_run(int steps, int count = 400, const FluidParams& params = restart_params()) {
  Scene s = restart_scene(count);
  PfvEffect fluid(params, s);
  fluid.set_plate_pressure(kBottom, 2e5);
  testing::run_coupled(s, fluid, steps);
  return {std::vector<double>(fluid.pressure().begin(), fluid.pressure().end()),
          s.particles.position, fluid.timings()};
}

void expect_same_bits(const Outcome& a, const Outcome& b) {
  ASSERT_EQ(a.pressure.size(), b.pressure.size());
  for (std::size_t c = 0; c < a.pressure.size(); ++c)
    ASSERT_EQ(a.pressure[c], b.pressure[c]) << "cell " << c;
  for (std::size_t i = 0; i < a.position.size(); ++i)
    ASSERT_EQ(a.position[i], b.position[i]) << "particle " << i;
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

// [fluid] remesh_lag > 0: the switch to a new mesh comes at a fixed step after
// its snapshot whether the build ran on a second thread (two) or at the snapshot
// (one), and the build is the same computation either way: the same bits. Each
// run has at least two lagged remeshes (interval 25 in 60 steps), so the test
// compares runs that did switch meshes in the background.
TEST(PfvEffect, LaggedRemeshGivesTheSameBitsOnOneAndTwoThreads) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(1);
  const Outcome one = straight_run(60, 1000, lagged_params());
  omp_set_num_threads(2);
  const Outcome two = straight_run(60, 1000, lagged_params());
  omp_set_num_threads(before);
  EXPECT_GE(one.timings.lagged_remeshes, 2);
  EXPECT_EQ(one.timings.lagged_remeshes, two.timings.lagged_remeshes);
  EXPECT_EQ(one.timings.remeshes, two.timings.remeshes);
  expect_same_bits(one, two);
}

// A checkpoint taken between a lagged remesh's snapshot and its switch keeps the
// snapshot; the resumed effect builds it again (same positions, same old mesh,
// same ordering inputs: the same mesh and factor) and switches at the same step.
TEST(PfvEffect, ResumeAcrossAPendingLaggedRemeshIsBitIdentical) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(2);
  const Outcome a = straight_run(80, 400, lagged_params());
  Scene s = restart_scene(400);
  {
    PfvEffect fluid(lagged_params(), s);
    fluid.set_plate_pressure(kBottom, 2e5);
    testing::run_coupled(s, fluid, 30); // a trigger at step 26 switches at step 34
    fluid.save_state(s);
  }
  ASSERT_EQ(s.state.at("fluid").count("pending_remesh_snapshot_step"), 1u)
      << "the checkpoint is not inside a lag window: the test would not test it";
  Scene copy = s;
  PfvEffect resumed(lagged_params(), copy);
  resumed.set_plate_pressure(kBottom, 2e5);
  testing::run_coupled(copy, resumed, 80 - 30);
  omp_set_num_threads(before);
  EXPECT_GE(a.timings.lagged_remeshes, 2);
  expect_same_bits(a, {std::vector<double>(resumed.pressure().begin(), resumed.pressure().end()),
                       copy.particles.position, resumed.timings()});
}

// Between snapshot and switch the old mesh keeps serving; only a sphere a quarter
// period from the old reference (where its continued position would go wrong)
// brings the switch forward. Here every sphere is moved 0.3 periods along x (a
// symmetry of the periodic layer) inside a window of 1000 steps: the next fluid
// step switches at once, and the new mesh, from the snapshot before the move, is
// due again there.
TEST(PfvEffect, ASphereNearTheContinuationLimitBringsTheSwitchForward) {
  FluidParams fp = lagged_params();
  fp.remesh_lag = 1000;
  Scene s = restart_scene(400);
  PfvEffect fluid(fp, s);
  testing::run_coupled(s, fluid, 30); // the interval's trigger at step 26: pending until 1026
  ASSERT_EQ(fluid.timings().lagged_remeshes, 0);
  for (Vec3& x : s.particles.position)
    x.x() += 0.3 * s.cell.size.x();
  testing::run_coupled(s, fluid, 2);
  EXPECT_EQ(fluid.timings().early_switches, 1);
  EXPECT_EQ(fluid.timings().lagged_remeshes, 1);
  EXPECT_EQ(fluid.timings().back_to_back_remeshes, 1);
  for (double p : fluid.pressure())
    ASSERT_TRUE(std::isfinite(p));
}

// The pending snapshot is validated like the rest of the restart state: a missing
// dataset is an error naming it.
TEST(PfvEffect, AMissingPendingRemeshDatasetIsNamed) {
  Scene s = restart_scene(400);
  {
    PfvEffect fluid(lagged_params(), s);
    testing::run_coupled(s, fluid, 30);
    fluid.save_state(s);
  }
  ASSERT_EQ(s.state.at("fluid").count("pending_remesh_snapshot_step"), 1u);
  s.state.at("fluid").erase("pending_remesh_dt");
  try {
    PfvEffect resumed(lagged_params(), s);
    FAIL() << "a checkpoint without /fluid/pending_remesh_dt was accepted";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("/fluid/pending_remesh_dt: missing"), std::string::npos)
        << e.what();
  }
}

} // namespace
} // namespace gouge::pfv
