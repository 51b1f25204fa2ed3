// gouge-shear on a tiny sample: glue, servo, a friction that rises and settles, and a
// deterministic result across thread counts and resumes.
#include "../support/stage_runner.hpp"
#include "io/checkpoint.hpp"
#include "io/time_series.hpp"
#include "scene_compare.hpp"
#include "thread_runs.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <hdf5.h>

using namespace gouge;
using namespace gouge::testing;

namespace {
const std::string kConfig = source_path("configs/test_small.toml");

/// generate + compact once per test binary, shared by the shear tests.
std::string compacted() {
  static std::string path = [] {
    const auto dir = scratch_dir("shear-input");
    const auto gen = (dir / "generate.h5").string(), out = (dir / "compact.h5").string();
    EXPECT_EQ(run_program("generate", "--config " + kConfig + " --out " + gen, dir).exit_code, 0);
    const RunResult r = run_program(
        "compact", "--config " + kConfig + " --in " + gen + " --out " + out + " --quiet", dir);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return out;
  }();
  return path;
}

/// Reads a column of a CSV written by TimeSeries ("name [unit]" headers).
std::vector<double> csv_column(const std::string& path, const std::string& name) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  int col = -1, k = 0;
  std::stringstream h(line);
  for (std::string cell; std::getline(h, cell, ','); ++k)
    if (cell.rfind(name + " [", 0) == 0) col = k;
  EXPECT_GE(col, 0) << name;
  std::vector<double> v;
  while (std::getline(in, line)) {
    std::stringstream r(line);
    std::string cell;
    for (int c = 0; c <= col; ++c)
      std::getline(r, cell, ',');
    v.push_back(std::stod(cell));
  }
  return v;
}
} // namespace

// The layer sheared at constant velocity under the servo: σ_n (each row is the mean over
// its 500 steps) stays within 2% of 5 MPa in at least 98% of the rows past the first 0.02
// of strain (where the start of shear jolts the servo), and within 5% in all of them: a
// 300-sphere layer carries the plate on a few tens of force chains, and when one fails
// (stick-slip) σ_n drops for a few hundred steps before the servo catches up. The test
// shears 5x faster than the paper to stay short, so the proportional servo gets 10x the
// gain to keep its lag (~ dilation rate / gain) well below 1%. The friction rises from
// its compacted value (peak > 0.3) and settles: the stage stops on its steady-state
// detector (tested on synthetic series in tests/dem) before max_strain, with μ_ss in a
// plausible range for 30° spheres (0.2-0.6) and the last quarter of the record within
// 0.1 of it (a 300-sphere layer fluctuates with a std of ~0.04).
TEST(Shear, FrictionRisesAndSettlesUnderServo) {
  const auto dir = scratch_dir("shear-run");
  const auto out = (dir / "shear.h5").string();
  const RunResult r = run_program("shear",
                                  "--config " + kConfig + " --in " + compacted() + " --out " + out +
                                      " --quiet --set shear.velocity=0.1 --set plate_servo.gain=10",
                                  dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto csv = (dir / "shear.csv").string();
  const auto strain = csv_column(csv, "shear_strain"), mu = csv_column(csv, "friction"),
             sn = csv_column(csv, "normal_stress");
  ASSERT_GT(strain.size(), 30u);
  int rows = 0, off_target = 0;
  double worst = 0;
  for (std::size_t k = 0; k < strain.size(); ++k)
    if (strain[k] > 0.02) {
      ++rows;
      off_target += std::abs(sn[k] - 5e6) > 0.02 * 5e6;
      worst = std::max(worst, std::abs(sn[k] / 5e6 - 1));
    }
  EXPECT_LE(off_target, 0.02 * rows) << "rows with sigma_n off by more than 2%";
  EXPECT_LT(worst, 0.05);
  EXPECT_LT(std::abs(mu.front()), 0.1); // compacted with 1° friction, at rest
  const double peak = *std::max_element(mu.begin(), mu.end());
  EXPECT_GT(peak, 0.3); // it rose
  double last = 0;
  const std::size_t quarter = mu.size() / 4;
  for (std::size_t k = mu.size() - quarter; k < mu.size(); ++k)
    last += mu[k] / quarter;
  CheckpointInfo info;
  read_checkpoint(out, &info, {"shear"});
  EXPECT_EQ(info.results.at("steady"), 1.0);       // stopped by the detector, not by max_strain
  EXPECT_LT(info.results.at("shear_strain"), 0.9); // test_small.toml's max_strain
  EXPECT_GT(info.results.at("mu_ss"), 0.2);
  EXPECT_LT(info.results.at("mu_ss"), 0.6);
  EXPECT_NEAR(last, info.results.at("mu_ss"), 0.1); // settled: the last quarter agrees
  EXPECT_GT(info.results.at("tau_ss"), 0);
  EXPECT_GT(info.results.at("porosity_ss"), 0.3);
}

// The steady-state stop band: stopped with stop_band 0, the run ends on the first steady
// row; with the default 0.25 the same run (the same path, the band only decides when to
// stop) goes on to the first steady row whose friction lies within 0.25 window standard
// deviations of the window mean. The attribute stop_friction_deviation is that row's
// (μ − μ_ss) / std, recomputable from the CSV's last row and the μ_ss attributes to their
// printed precision (the CSV holds 17 significant digits: 1e-9 is ample).
TEST(Shear, StopBandEndsOnARowOfMeanFriction) {
  const auto dir = scratch_dir("shear-stop-band");
  // This 300-sphere layer still softens slowly at strain 0.5 (its window trend hovers at
  // the default 0.02 tolerance), so the tolerance is doubled for both runs.
  const std::string common = "--config " + kConfig + " --in " + compacted() +
                             " --quiet --set shear.velocity=0.1 --set plate_servo.gain=10 " +
                             "--set shear.steady_trend_tolerance=0.04";
  std::vector<double> stops;
  std::vector<std::vector<double>> frictions;
  for (const char* band : {"0", "0.25"}) {
    const auto sub = dir / (std::string("band-") + band);
    std::filesystem::create_directories(sub);
    const auto out = (sub / "shear.h5").string();
    const RunResult r =
        run_program("shear", common + " --out " + out + " --set shear.stop_band=" + band, sub);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    CheckpointInfo info;
    read_checkpoint(out, &info, {"shear"});
    EXPECT_EQ(info.results.at("steady"), 1.0) << band;
    const auto mu = csv_column((sub / "shear.csv").string(), "friction");
    const double deviation = (mu.back() - info.results.at("mu_ss")) / info.results.at("mu_ss_std");
    EXPECT_NEAR(info.results.at("stop_friction_deviation"), deviation, 1e-9) << band;
    if (std::string(band) != "0") {
      EXPECT_LE(std::abs(deviation), 0.25);
    }
    stops.push_back(info.results.at("shear_strain"));
    frictions.push_back(mu);
  }
  EXPECT_GE(stops[1], stops[0]);
  // The banded run's rows begin with every row of the first-steady run, to the bit.
  const auto& first = frictions[0];
  const auto& banded = frictions[1];
  ASSERT_GE(banded.size(), first.size());
  EXPECT_TRUE(std::equal(first.begin(), first.end(), banded.begin()));
}

// Glued particles keep their offsets to their plate: over the run, each moved exactly as
// its plate did (to round-off of the path, 1e-12 m), and the free ones did not.
TEST(Shear, GluedParticlesMoveWithTheirPlate) {
  const auto dir = scratch_dir("shear-glue");
  const auto out = (dir / "shear.h5").string();
  ASSERT_EQ(run_program("shear",
                        "--config " + kConfig + " --in " + compacted() + " --out " + out +
                            " --quiet --set shear.max_steps=4000",
                        dir)
                .exit_code,
            0);
  CheckpointInfo i0, i1;
  const Scene before = read_checkpoint(compacted(), &i0, {});
  const Scene after = read_checkpoint(out, &i1, {});
  const Vec3 top_move = after.plates[kTop].position - before.plates[kTop].position;
  int glued_top = 0, glued_bottom = 0;
  for (std::size_t p = 0; p < after.particles.size(); ++p) {
    const Vec3 d = after.cell.shortest(after.particles.position[p] - before.particles.position[p]);
    if (after.particles.group[p] == 2) {
      ++glued_top;
      EXPECT_NEAR((d - top_move).norm(), 0, 1e-12);
    } else if (after.particles.group[p] == 1) {
      ++glued_bottom;
      EXPECT_NEAR(d.norm(), 0, 1e-15);
    }
  }
  EXPECT_GT(glued_top, 10);
  EXPECT_GT(glued_bottom, 10);
  EXPECT_GT(top_move.x(), 0);
}

// Same input and config: identical checkpoints with 1 and 2 threads.
TEST(Shear, DeterministicAcrossThreads) {
  const ThreadRuns r =
      run_on_one_and_two_threads("shear",
                                 "--config " + kConfig + " --in " + compacted() +
                                     " --quiet --set shear.max_steps=3000 --set shear.velocity=0.2",
                                 "shear-determinism");
  ASSERT_FALSE(r.one.particles.size() == 0);
  expect_same_state(r.one, r.two);
}

// A checkpoint of schema 1 (restart state in positional arrays, before named keys) given
// as --in: the program stops before its first step with one line naming the file and
// saying what to do, exit 1, and writes nothing.
TEST(Shear, SchemaOneInputIsRefusedBeforeAnythingIsWritten) {
  const auto dir = scratch_dir("shear-schema-one");
  const auto old = (dir / "compact-schema1.h5").string(), out = (dir / "shear.h5").string();
  std::filesystem::copy_file(compacted(), old, std::filesystem::copy_options::overwrite_existing);
  const hid_t f = H5Fopen(old.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t a = H5Aopen(f, "schema_version", H5P_DEFAULT);
  ASSERT_GE(a, 0);
  const int one = 1;
  ASSERT_GE(H5Awrite(a, H5T_NATIVE_INT, &one), 0);
  H5Aclose(a);
  ASSERT_GE(H5Fclose(f), 0);
  const RunResult r =
      run_program("shear", "--config " + kConfig + " --in " + old + " --out " + out, dir);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(old + ": schema_version is 1 (restart state in positional arrays), "
                                "this gouge reads 2: rerun the stage that wrote it"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(dir / "shear.csv"));
}
