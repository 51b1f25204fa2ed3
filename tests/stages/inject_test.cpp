// The inject stage as a user runs it: thread independence of the coupled
// DEM-PFV run (docs/design.md §3.5: every parallel loop writes per item and gathers in a
// fixed order, and the pressure solve does not depend on the thread count).
#include "io/checkpoint.hpp"
#include "io/series_csv.hpp"
#include "scene_compare.hpp"
#include "stage_chain.hpp"
#include "thread_runs.hpp"

#include <gtest/gtest.h>

using namespace gouge;
using namespace gouge::testing;

namespace {
const std::string kConfig = source_path("configs/test_small.toml");

/// The row where the pressure steps start: the relaxation's last row (0 without one).
std::size_t pressure_start_row(const SeriesTable& t) {
  const int relaxing = t.find("relaxing");
  std::size_t last = 0;
  for (std::size_t k = 0; relaxing >= 0 && k < t.rows(); ++k)
    if (t.columns[relaxing][k] != 0) last = k;
  return last;
}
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

// A row's imposed_pressure is the pressure the steps before it imposed, not the
// next level's: with a level every 100 steps and a row every 100 steps, every
// row is on a level boundary, where the two differ by a whole pressure step.
// Water drains this thin layer within a few steps (L^2 mu n / (k K_f) ~ 1e-8 s,
// about one time step), so the mean pore pressure of each row sits on the
// pressure it reports, within the few kPa the skeleton's compaction adds; the
// next level would be 100 kPa off. The stored critical pressure (if the layer
// slips) and the snapshots use the same convention.
TEST(Inject, RowsReportThePressureTheStateWasComputedUnder) {
  const StageChain c = stage_chain("shear", "inject-applied-pressure");
  const std::string out = (c.dir / "inject.h5").string();
  const RunResult r =
      run_program("inject",
                  "--config " + kConfig + " --quiet --in " + c.shear + " --out " + out +
                      " --set inject.max_steps=600 --set output.csv_interval=100"
                      " --set inject.steps_per_pressure_step=100"
                      " --set inject.pressure_step=1e5",
                  c.dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto t = read_series_csv((c.dir / "inject.csv").string());
  ASSERT_TRUE(t.has_value());
  const int step = t->find("step"), imposed = t->find("imposed_pressure"),
            mean = t->find("mean_pore_pressure");
  ASSERT_GE(step, 0);
  ASSERT_GE(imposed, 0);
  ASSERT_GE(mean, 0);
  ASSERT_GE(t->find("relaxing"), 0);
  const std::size_t first = pressure_start_row(*t);
  ASSERT_GE(t->rows(), first + 6);
  const double start = t->columns[step][first];
  for (std::size_t k = first + 1; k < t->rows(); ++k) {
    const auto n = static_cast<std::int64_t>(t->columns[step][k] - start);
    ASSERT_EQ(n % 100, 0) << "row " << k;
    EXPECT_DOUBLE_EQ(t->columns[imposed][k], double((n - 1) / 100) * 1e5) << "row " << k;
    EXPECT_NEAR(t->columns[mean][k], t->columns[imposed][k], 2e4) << "row " << k;
  }
}

// The relaxation before the pressure steps (dem/shear_relaxation.hpp) ends at the first
// check interval whose means meet both criteria: |<tau> - tau_target| <= 1e-3 tau_target
// and |<v_x>| <= relax_plate_velocity. With a row every check interval (100 steps), each
// relaxing row holds the same interval means the test used (the row's tau is the plate
// stress mean over its steps, its slip velocity the plate's displacement over its time),
// so the last relaxing row meets both (to rounding: 1e-9 relative) and no earlier one
// does; no pressure is imposed while relaxing, and the steps counted match the rows.
TEST(Inject, RelaxationEndsWhenTauAndThePlateSettle) {
  const StageChain c = stage_chain("shear", "inject-relaxation");
  const std::string out = (c.dir / "inject.h5").string();
  const RunResult r =
      run_program("inject",
                  "--config " + kConfig + " --quiet --in " + c.shear + " --out " + out +
                      " --set inject.max_steps=300 --set output.csv_interval=100"
                      " --set inject.relax_check_interval=100",
                  c.dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  CheckpointInfo info;
  read_checkpoint(out, &info, {});
  ASSERT_EQ(info.results.at("relaxation_settled"), 1.0);
  const double target = info.results.at("shear_stress_target");
  const double v_max = 1e-4; // relax_plate_velocity's default
  const auto t = read_series_csv((c.dir / "inject.csv").string());
  ASSERT_TRUE(t.has_value());
  const int step = t->find("step"), relaxing = t->find("relaxing"), tau = t->find("shear_stress"),
            v = t->find("slip_velocity"), imposed = t->find("imposed_pressure");
  const std::size_t last = pressure_start_row(*t);
  for (std::size_t k = 0; k <= last; ++k) {
    EXPECT_NE(t->columns[relaxing][k], 0.0) << "row " << k << " of the relaxation";
    EXPECT_EQ(t->columns[imposed][k], 0.0) << "row " << k;
  }
  ASSERT_GT(last, 2u) << "the shear's steady state is not already relaxed";
  auto settled = [&](std::size_t k) {
    return std::abs(t->columns[tau][k] / target - 1) <= 1e-3 * (1 + 1e-9) &&
           std::abs(t->columns[v][k]) <= v_max * (1 + 1e-9);
  };
  EXPECT_TRUE(settled(last)) << "tau/target - 1 = " << t->columns[tau][last] / target - 1
                             << ", v = " << t->columns[v][last];
  for (std::size_t k = 1; k < last; ++k)
    EXPECT_FALSE(settled(k)) << "row " << k << " settled before the relaxation ended";
  EXPECT_EQ(info.results.at("relaxation_steps"), t->columns[step][last] - t->columns[step][0]);
}

// The drained limit ([inject] fluid_model = "drained"): no fluid; the pore pressure is the
// imposed one everywhere, so the contacts carry sigma_n - P (Terzaghi) and the normal servo
// holds that on the top plate. Rows report P as the pore pressure, the contacts' stress as
// the effective one and their sum as the total. A pressure step unloads the contacts by
// the whole step at once (5e5 Pa here, 10% of sigma_n), which the PI servo (gain 10, as
// the tiny pipeline's) takes about 200 steps to follow, overshooting by about 1%; past each
// level's first 300 steps the row-mean effective stress is within 1.5% of sigma_n of
// sigma_n - P. No fluid state is written.
TEST(Inject, DrainedLimitHoldsSigmaNMinusPOnTheContacts) {
  const StageChain c = stage_chain("shear", "inject-drained");
  const std::string out = (c.dir / "inject.h5").string();
  const RunResult r =
      run_program("inject",
                  "--config " + kConfig + " --quiet --in " + c.shear + " --out " + out +
                      " --set inject.fluid_model=drained --set inject.max_steps=3000"
                      " --set output.csv_interval=100 --set inject.steps_per_pressure_step=1000"
                      " --set inject.pressure_step=5e5 --set plate_servo.gain=10",
                  c.dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  CheckpointInfo info;
  const Scene scene = read_checkpoint(out, &info, {});
  EXPECT_EQ(scene.state.count("fluid"), 0u) << "the drained run has no fluid";
  const auto t = read_series_csv((c.dir / "inject.csv").string());
  ASSERT_TRUE(t.has_value());
  const int step = t->find("step"), imposed = t->find("imposed_pressure"),
            mean = t->find("mean_pore_pressure"), total = t->find("normal_stress"),
            effective = t->find("effective_normal_stress");
  const std::size_t first = pressure_start_row(*t);
  const double sigma_n = 5e6;
  int checked = 0;
  for (std::size_t k = first + 1; k < t->rows(); ++k) {
    const auto n = static_cast<std::int64_t>(t->columns[step][k] - t->columns[step][first]);
    const double p = t->columns[imposed][k];
    EXPECT_EQ(t->columns[mean][k], p) << "row " << k;
    EXPECT_NEAR(t->columns[total][k], t->columns[effective][k] + p, 1e-6 * sigma_n) << "row " << k;
    if ((n - 1) % 1000 < 300) continue; // the servo settling into a new level
    EXPECT_NEAR(t->columns[effective][k], sigma_n - p, 0.015 * sigma_n) << "row " << k;
    ++checked;
  }
  EXPECT_GE(checked, 10);
  EXPECT_EQ(t->columns[imposed].back(), 1e6) << "three levels: 0, 0.5 and 1 MPa";
}
