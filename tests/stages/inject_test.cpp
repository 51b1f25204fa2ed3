// The inject stage as a user runs it: thread independence of the coupled
// DEM-PFV run (DESIGN.md §3: every parallel loop writes per item and gathers in a
// fixed order, and the pressure solve does not depend on the thread count).
#include "io/checkpoint.hpp"
#include "scene_compare.hpp"
#include "stage_chain.hpp"

#include <gtest/gtest.h>

using namespace gouge;
using namespace gouge::testing;

namespace {
const std::string kConfig = source_path("configs/test_small.toml");
} // namespace

// Same input and config: identical checkpoints with 1 and 2 threads, across a
// pressure step and a remesh (which re-orders and re-factorizes the system).
TEST(Inject, DeterministicAcrossThreads) {
  const auto dir = scratch_dir("inject-determinism");
  setenv("GOUGE_MIN_PARALLEL_ITEMS", "1", 1); // small scene, every loop on its parallel path
  setenv("OMP_WAIT_POLICY", "passive", 1);    // tests run side by side: do not spin
  setenv("OPENBLAS_NUM_THREADS", "1", 1);     // as the Makefile runs the programs
  const std::string base = "--config " + kConfig + " --quiet --in " +
                           stage_chain("shear", "inject-determinism-chain").shear +
                           " --set inject.max_steps=1600 --set inject.steps_per_pressure_step=600"
                           " --set inject.pressure_step=2e5 --set fluid.remesh_interval=700";
  for (int t : {1, 2})
    ASSERT_EQ(run_program("inject",
                          base + " --threads " + std::to_string(t) + " --out " +
                              (dir / ("t" + std::to_string(t) + ".h5")).string(),
                          dir)
                  .exit_code,
              0);
  unsetenv("GOUGE_MIN_PARALLEL_ITEMS");
  unsetenv("OMP_WAIT_POLICY");
  CheckpointInfo a, b;
  const Scene one = read_checkpoint((dir / "t1.h5").string(), &a, {});
  const Scene two = read_checkpoint((dir / "t2.h5").string(), &b, {});
  expect_same_state(one, two);
  ASSERT_TRUE(one.state.count("fluid") && two.state.count("fluid"));
  const auto& p1 = one.state.at("fluid").at("pressure").real;
  EXPECT_FALSE(p1.empty());
  EXPECT_EQ(p1, two.state.at("fluid").at("pressure").real) << "pore pressures differ";
  for (const auto& [key, value] : a.results)
    EXPECT_EQ(b.results.at(key), value) << key;
}
