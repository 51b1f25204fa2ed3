// Interruption and resume (docs/design.md §4.1, issue 6): SIGINT during a stage writes a
// resumable checkpoint and exits 130; --resume continues it, and the result is
// bit-identical to an uninterrupted run. The interrupt is sent by the process to itself
// at a chosen step (GOUGE_TEST_INTERRUPT_STEP), through the real signal handler.
#include "io/checkpoint.hpp"
#include "scene_compare.hpp"
#include "stage_chain.hpp"

#include <gtest/gtest.h>

#include <functional>

using namespace gouge;
using namespace gouge::testing;

namespace {
const std::string kConfig = source_path("configs/test_small.toml");

/// The CSV's cells, less the columns that hold wall-clock times (they are measurements of
/// the machine, not of the simulation).
std::vector<std::vector<std::string>> csv_without_wall_times(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::vector<bool> keep;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells, kept;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');)
      cells.push_back(c);
    if (keep.empty())
      for (const auto& c : cells)
        keep.push_back(c.find("_time [s]") == std::string::npos);
    for (std::size_t k = 0; k < cells.size() && k < keep.size(); ++k)
      if (keep[k]) kept.push_back(cells[k]);
    rows.push_back(kept);
  }
  return rows;
}

/// Runs `stage` once straight through and once interrupted before step `at` and
/// resumed; the two final checkpoints and CSVs must agree to the bit. `loop`, when given,
/// is the stage loop the step counts in (inject: "inject-relaxation" or "inject", the
/// pressure phase); `check_resume`, when given, looks at the resumable checkpoint the
/// interrupt wrote.
void expect_resume_exact(const std::string& stage, const std::string& in, const std::string& extra,
                         int at, const std::string& loop = "",
                         const std::function<void(const Scene&)>& check_resume = nullptr) {
  const auto dir = scratch_dir("resume-" + stage);
  const std::string base = "--config " + kConfig + " --quiet --in " + in + " " + extra;
  const auto whole = (dir / "whole.h5").string(), parts = (dir / "parts.h5").string();
  ASSERT_EQ(run_program(stage, base + " --out " + whole, dir).exit_code, 0);
  setenv("GOUGE_TEST_INTERRUPT_STEP", std::to_string(at).c_str(), 1);
  setenv("GOUGE_TEST_INTERRUPT_LOOP", loop.c_str(), 1);
  const RunResult first = run_program(stage, base + " --out " + parts, dir);
  unsetenv("GOUGE_TEST_INTERRUPT_STEP");
  unsetenv("GOUGE_TEST_INTERRUPT_LOOP");
  ASSERT_EQ(first.exit_code, 130) << first.output;
  EXPECT_NE(first.output.find("--resume"), std::string::npos) << first.output;
  ASSERT_TRUE(std::filesystem::exists(dir / "parts-resume.h5"));
  if (check_resume) check_resume(read_checkpoint((dir / "parts-resume.h5").string(), nullptr, {}));
  EXPECT_FALSE(std::filesystem::exists(parts)) << "an interrupted run writes no final output";
  const RunResult second = run_program(stage, base + " --out " + parts + " --resume", dir);
  ASSERT_EQ(second.exit_code, 0) << second.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "parts-resume.h5")) << "removed once finished";
  CheckpointInfo a, b;
  expect_same_state(read_checkpoint(whole, &a, {}), read_checkpoint(parts, &b, {}));
  for (const auto& [key, value] : a.results)
    EXPECT_EQ(b.results.at(key), value) << key;
  EXPECT_EQ(csv_without_wall_times(dir / "whole.csv"), csv_without_wall_times(dir / "parts.csv"))
      << "time series differ";
}
} // namespace

TEST(Resume, CompactIsBitIdentical) {
  expect_resume_exact("compact", stage_chain("generate", "resume-chain").generate,
                      "--set compact.max_steps=3000", 1700);
}

TEST(Resume, ShearIsBitIdentical) {
  expect_resume_exact("shear", stage_chain("compact", "resume-chain").compact,
                      "--set shear.max_steps=3000 --set shear.velocity=0.2", 1234);
}

// With rolling resistance on, its per-contact history (the moments M_r, kept beside the
// contact list by the engine) goes into the resumable checkpoint and is read back: the
// resumed shear and its final rolling moments are those of the uninterrupted run, to the bit.
TEST(Resume, ShearWithRollingResistanceIsBitIdentical) {
  const std::string rolling = "--set shear.max_steps=3000 --set shear.velocity=0.2 "
                              "--set material.rolling=elastic_plastic";
  expect_resume_exact("shear", stage_chain("compact", "resume-chain").compact, rolling, 1234, "",
                      [](const Scene& s) {
                        const auto g = s.state.find("contact_history");
                        ASSERT_NE(g, s.state.end()) << "no rolling history in the checkpoint";
                        EXPECT_GT(g->second.at("rolling_moment").real.size(), 0u);
                      });
  // expect_resume_exact's folder (scratch_dir("resume-shear"), which would empty it).
  const auto dir = std::filesystem::temp_directory_path() /
                   ("gouge-test-resume-shear-" + std::to_string(::getpid()));
  const Scene whole = read_checkpoint((dir / "whole.h5").string(), nullptr, {});
  const Scene parts = read_checkpoint((dir / "parts.h5").string(), nullptr, {});
  const StateGroup& a = whole.state.at("contact_history");
  const StateGroup& b = parts.state.at("contact_history");
  EXPECT_EQ(a.at("rolling_pairs").integer, b.at("rolling_pairs").integer);
  EXPECT_EQ(a.at("rolling_moment").real, b.at("rolling_moment").real);
  double largest = 0;
  for (double m : a.at("rolling_moment").real)
    largest = std::max(largest, std::abs(m));
  EXPECT_GT(largest, 0) << "the rolling part never acted";
}

// Across a pressure step (every 1000 steps here) and a remesh of the pore network
// (remesh_interval 1000): interrupted at step 1500 of the pressure phase (after the
// relaxation), the resumed run crosses the step and remesh at 2000 with the restored
// fluid state and servo integral.
TEST(Resume, InjectIsBitIdenticalAcrossPressureStepAndRemesh) {
  expect_resume_exact("inject", stage_chain("shear", "resume-chain").shear,
                      "--set inject.max_steps=2600 --set inject.steps_per_pressure_step=1000 "
                      "--set inject.pressure_step=2e5 --set fluid.remesh_interval=1000",
                      1500, "inject");
}

// Interrupted within the relaxation before the pressure steps (about 12,000 steps on this
// scene), the resumed run ends it at the same step (its interval sums and the servos'
// integrals are in the checkpoint) and goes on into the pressure phase. The resumable
// checkpoint keeps the test's progress under named keys (schema 2), one value each, and
// no positional array.
TEST(Resume, InjectIsBitIdenticalAcrossTheRelaxation) {
  expect_resume_exact(
      "inject", stage_chain("shear", "resume-chain").shear,
      "--set inject.max_steps=400 --set inject.steps_per_pressure_step=200 "
      "--set inject.pressure_step=2e5",
      777, "inject-relaxation", [](const Scene& s) {
        const StateGroup& g = s.state.at("inject");
        EXPECT_EQ(g.count("progress"), 0u) << "schema 1's positional array";
        for (const char* key : {"relaxation_start_step", "relaxation_over", "relaxation_settled",
                                "pressure_start_step", "pressure_start_slip", "pressure_start_time",
                                "stage_start_slip", "last_row_slip", "last_row_time",
                                "start_snapshot_written", "snapshots_written", "rupture_fired",
                                "critical_pressure", "rupture_slip", "relaxation_shear_stress_sum",
                                "relaxation_plate_velocity_sum", "relaxation_interval_steps"}) {
          ASSERT_EQ(g.count(key), 1u) << key;
          EXPECT_EQ(g.at(key).real.size(), 1u) << key;
        }
        EXPECT_EQ(g.at("relaxation_over").real[0], 0.0) << "interrupted within the relaxation";
        EXPECT_EQ(s.state.at("plate_stress_mean").count("sums"), 0u);
        EXPECT_EQ(s.state.at("plate_stress_mean").count("normal_stress_sum"), 1u);
      });
}

// A background remesh pending at the interrupt ([fluid] remesh_lag 300: the interval's
// trigger at 400 switches at 700, the interrupt comes at step 600 of the pressure phase): the
// resumable checkpoint holds the snapshot, the resumed run builds it again and switches at the same
// step, and the results are those of the uninterrupted run.
TEST(Resume, InjectIsBitIdenticalAcrossAPendingBackgroundRemesh) {
  expect_resume_exact("inject", stage_chain("shear", "resume-chain").shear,
                      "--threads 2 --set inject.max_steps=1200 "
                      "--set inject.steps_per_pressure_step=500 --set inject.pressure_step=2e5 "
                      "--set fluid.remesh_interval=400 --set fluid.remesh_lag=300",
                      600, "inject", [](const Scene& s) {
                        ASSERT_EQ(s.state.at("fluid").count("pending_remesh_snapshot_step"), 1u)
                            << "no remesh pending at the interrupt: the test would not test it";
                      });
}
