// gouge-study with replicate shears (issue 25, item 8): every injection value runs on each
// shear, and the table shows means over the replicates and the reference's scatter between
// them. Small sample (configs/test_small.toml), one knob, a short pressure ladder.
#include "io/checkpoint.hpp"
#include "stage_chain.hpp"

#include <cmath>
#include <fstream>
#include <gtest/gtest.h>
#include <map>
#include <vector>

using namespace gouge;
using namespace gouge::testing;

namespace {

/// The tolerance of a value study.csv shows with 6 significant digits.
double shown_tolerance(double v) {
  return 1e-5 * std::abs(v) + 1e-9;
}

/// study.csv as (knob, value, observable) → value_shown ("—" as NaN).
std::map<std::string, double> read_study_csv(const std::filesystem::path& csv) {
  std::map<std::string, double> v;
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line); // header: knob,value,reference,wall_seconds,steps,observable,value_shown
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream s(line);
    for (std::string x; std::getline(s, x, ',');)
      f.push_back(x);
    if (f.size() != 7) continue;
    v[f[0] + "/" + f[1] + "/" + f[5]] = f[6] == "—" ? NAN : std::stod(f[6]);
  }
  return v;
}

/// A root attribute of an injection's checkpoint, NaN when absent.
double result_of(const std::filesystem::path& inject, const std::string& key) {
  CheckpointInfo info;
  read_checkpoint(inject.string(), &info, {"inject"});
  const auto it = info.results.find(key);
  return it == info.results.end() ? NAN : it->second;
}

// The pressure ladder of the study's injections: 0.2 MPa levels of 300 steps at 0.6 τ_ss
// (Coulomb: about 10 levels to the slip), three time-series rows per level so that the
// onset has levels to take the creep from; the relaxation is capped short.
const char* kLadder = "--set inject.pressure_step=2e5 --set inject.shear_stress_ratio=0.6 "
                      "--set inject.relax_max_steps=3000 --set inject.max_steps=20000 "
                      "--set output.csv_interval=100";

} // namespace

// Two shears of the small scene (seeds 7 and 8), the solve_interval knob: the runs land in
// one folder per value and seed, and each row's trigger pressure and onset are the means
// of its two runs' attributes (an onset not reached is left out of the mean, "—" when
// neither run reached one), with the sample standard deviation |a - b| / sqrt 2 beside
// the reference. The table shows kPa to 6 significant digits: a relative 1e-5 is its
// rounding.
TEST(Study, ReplicateShearsGiveMeansAndTheScatterBetweenSeeds) {
  const StageChain a = stage_chain("shear", "study-seed7");
  const StageChain b = stage_chain("shear", "study-seed8", "--set sample.seed=8");
  const auto dir = scratch_dir("study-replicates");
  const RunResult r = run_program(
      "study",
      "--config " + a.config + " --quiet --knobs solve_interval --steps-per-level 300 " +
          "--shear " + a.shear + " " + b.shear + " --work " + (dir / "work").string() + " --out " +
          (dir / "out").string() + " " + kLadder,
      dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto csv = read_study_csv(dir / "out" / "study.csv");
  const auto run = [&](const std::string& value, int seed) {
    return dir / "work" / ("solve_interval-" + value + "-seed" + std::to_string(seed)) /
           "inject.h5";
  };
  for (const std::string value : {"1", "2", "5", "10"}) {
    const std::string row = "solve_interval/" + value + "/";
    const double p1 = result_of(run(value, 1), "critical_pressure");
    const double p2 = result_of(run(value, 2), "critical_pressure");
    ASSERT_TRUE(std::isfinite(p1) && std::isfinite(p2)) << "value " << value << ": no rupture";
    const double mean = 0.5 * (p1 + p2) * 1e-3;
    EXPECT_NEAR(csv.at(row + "critical_pressure"), mean, shown_tolerance(mean)) << value;
    std::vector<double> onsets;
    for (int seed : {1, 2})
      if (const double o = result_of(run(value, seed), "onset_pore_pressure"); std::isfinite(o))
        onsets.push_back(o);
    if (onsets.empty())
      EXPECT_TRUE(std::isnan(csv.at(row + "onset_pore_pressure"))) << value;
    else {
      const double onset = (onsets.front() + onsets.back()) / 2 * 1e-3;
      EXPECT_NEAR(csv.at(row + "onset_pore_pressure"), onset, shown_tolerance(onset)) << value;
    }
  }
  const double r1 = result_of(run("1", 1), "critical_pressure");
  const double r2 = result_of(run("1", 2), "critical_pressure");
  const double sd = std::abs(r1 - r2) / std::sqrt(2.0) * 1e-3;
  EXPECT_NEAR(csv.at("solve_interval/1/critical_pressure_seed_sd"), sd, shown_tolerance(sd));
  // The reference's error against itself is zero on every replicate.
  EXPECT_EQ(csv.at("solve_interval/1/critical_pressure_error"), 0.0);
  std::ifstream md(dir / "out" / "study.md");
  const std::string text((std::istreambuf_iterator<char>(md)), {});
  EXPECT_NE(text.find("Over 2 replicate shears"), std::string::npos) << text;
}

// A replicate that does not exist is named, exit 1, before any run: no work folder and no
// table are written.
TEST(Study, AMissingReplicateShearIsNamedAndNothingRuns) {
  const StageChain a = stage_chain("shear", "study-missing");
  const auto dir = scratch_dir("study-missing-out");
  const std::string missing = (dir / "no-such-shear.h5").string();
  const RunResult r = run_program("study",
                                  "--config " + a.config + " --quiet --knobs solve_interval " +
                                      "--shear " + a.shear + " " + missing + " --work " +
                                      (dir / "work").string() + " --out " + (dir / "out").string(),
                                  dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(missing), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--shear"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "work"));
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "study.csv"));
}

namespace {

/// The lines of study.csv that belong to `knob`, in order.
std::vector<std::string> csv_lines_of(const std::filesystem::path& csv, const std::string& knob) {
  std::vector<std::string> lines;
  std::ifstream in(csv);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(knob + ",", 0) == 0) lines.push_back(line);
  return lines;
}

} // namespace

// A second study of the same scene into the same --out, of another knob, adds that knob's
// section and rows and keeps the first one's as they were: a paper-size study can be run a
// knob at a time (hours each) into one table. The step factors are the caller's, the
// smallest the reference.
TEST(Study, AStudyOfAnotherKnobKeepsTheEarlierKnobsRows) {
  const StageChain a = stage_chain("shear", "study-merge");
  const auto dir = scratch_dir("study-merge-out");
  const std::string common = "--config " + a.config + " --quiet --work " + (dir / "work").string() +
                             " --out " + (dir / "out").string() + " " + kLadder;
  const RunResult first = run_program(
      "study", common + " --knobs solve_precision --steps-per-level 300 --shear " + a.shear, dir);
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const auto csv = dir / "out" / "study.csv";
  const auto precision_rows = csv_lines_of(csv, "solve_precision");
  ASSERT_FALSE(precision_rows.empty());
  const RunResult second = run_program("study",
                                       common + " --knobs step_factor --step-factors 0.5 0.4 " +
                                           "--strain 0.01 --compact " + a.compact,
                                       dir);
  ASSERT_EQ(second.exit_code, 0) << second.output;
  EXPECT_EQ(csv_lines_of(csv, "solve_precision"), precision_rows);
  const auto step_rows = csv_lines_of(csv, "step_factor");
  ASSERT_FALSE(step_rows.empty());
  // Rows: knob,value,reference,...; the smaller factor is the reference.
  EXPECT_EQ(step_rows.front().rfind("step_factor,0.4,1,", 0), 0u) << step_rows.front();
  EXPECT_EQ(step_rows.back().rfind("step_factor,0.5,0,", 0), 0u) << step_rows.back();
  std::ifstream md(dir / "out" / "study.md");
  const std::string text((std::istreambuf_iterator<char>(md)), {});
  const auto precision_at = text.find("\n## solve_precision\n");
  const auto step_at = text.find("\n## step_factor\n");
  ASSERT_NE(precision_at, std::string::npos) << text;
  ASSERT_NE(step_at, std::string::npos) << text;
  EXPECT_LT(precision_at, step_at);
  EXPECT_EQ(text.find("\n## solve_precision\n", precision_at + 1), std::string::npos) << text;
}

// A step factor out of [time] step_factor's range is named, exit 1, before any run.
TEST(Study, AStepFactorOutOfRangeIsNamedAndNothingRuns) {
  const StageChain a = stage_chain("compact", "study-bad-factor");
  const auto dir = scratch_dir("study-bad-factor-out");
  const RunResult r = run_program("study",
                                  "--config " + a.config + " --quiet --knobs step_factor " +
                                      "--step-factors 0.5 1.5 --compact " + a.compact + " --work " +
                                      (dir / "work").string() + " --out " + (dir / "out").string(),
                                  dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("step_factor"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "work"));
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}
