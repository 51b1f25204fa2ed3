// The inject stage as a user runs it: thread independence of the coupled
// DEM-PFV run (DESIGN.md §3: every parallel loop writes per item and gathers in a
// fixed order, and the pressure solve does not depend on the thread count).
#include "io/checkpoint.hpp"
#include "scene_compare.hpp"
#include "stage_chain.hpp"
#include "thread_runs.hpp"

#include <gtest/gtest.h>

using namespace gouge;
using namespace gouge::testing;

namespace {
const std::string kConfig = source_path("configs/test_small.toml");
} // namespace

// Same input and config: identical checkpoints with 1 and 2 threads, across a
// pressure step and a remesh (which re-orders and re-factorizes the system).
TEST(Inject, DeterministicAcrossThreads) {
  const ThreadRuns r = run_on_one_and_two_threads(
      "inject",
      "--config " + kConfig + " --quiet --in " +
          stage_chain("shear", "inject-determinism-chain").shear +
          " --set inject.max_steps=1600 --set inject.steps_per_pressure_step=600"
          " --set inject.pressure_step=2e5 --set fluid.remesh_interval=700",
      "inject-determinism");
  ASSERT_FALSE(r.one.particles.size() == 0);
  expect_same_state(r.one, r.two);
  ASSERT_TRUE(r.one.state.count("fluid") && r.two.state.count("fluid"));
  const auto& p1 = r.one.state.at("fluid").at("pressure").real;
  EXPECT_FALSE(p1.empty());
  EXPECT_EQ(p1, r.two.state.at("fluid").at("pressure").real) << "pore pressures differ";
  for (const auto& [key, value] : r.one_info.results)
    EXPECT_EQ(r.two_info.results.at(key), value) << key;
}
