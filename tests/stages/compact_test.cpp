// gouge-compact: reaches the target stress, restarts exactly, thread-count
// independent, and refuses bad input without writing anything.
#include "io/checkpoint.hpp"
#include "scene_compare.hpp"
#include "../support/stage_runner.hpp"

#include <gtest/gtest.h>
#include <set>

using namespace gouge;
using namespace gouge::testing;

namespace {
const std::string kConfig = source_path("configs/test_small.toml");

std::string generate(const std::filesystem::path& dir) {
  const auto out = (dir / "generate.h5").string();
  const RunResult r = run_program("generate", "--config " + kConfig + " --out " + out, dir);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return out;
}
std::string compact(const std::filesystem::path& dir, const std::string& in,
                    const std::string& name, const std::string& extra) {
  const auto out = (dir / name).string();
  const RunResult r = run_program(
      "compact", "--config " + kConfig + " --in " + in + " --out " + out + " --quiet " + extra,
      dir);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return out;
}
} // namespace

// The servo and damping bring the layer to σ_n within the 1% stress tolerance with the
// unbalanced force ratio below 1% (the stage's stated equilibrium criterion).
TEST(Compact, ReachesTargetStressInEquilibrium) {
  const auto dir = scratch_dir("compact-target");
  const auto out = compact(dir, generate(dir), "compact.h5", "");
  CheckpointInfo info;
  const Scene s = read_checkpoint(out, &info, {"compact"});
  EXPECT_EQ(info.results.at("converged"), 1.0);
  EXPECT_NEAR(info.results.at("normal_stress"), 5e6, 0.01 * 5e6);
  EXPECT_LT(info.results.at("unbalanced_force"), 0.01);
  // A dense random packing of low-friction spheres: porosity near random close packing.
  EXPECT_GT(info.results.at("porosity_gap"), 0.30);
  EXPECT_LT(info.results.at("porosity_gap"), 0.45);
  EXPECT_TRUE(std::filesystem::exists(dir / "compact.csv"));
}

// 2N steps in one run equal N steps, a checkpoint, and N more: the checkpoint holds the
// whole state (positions, half-step velocities, contact history, plates), and the force
// sums do not depend on when the neighbour list was rebuilt. With 1 and 2 threads, and
// 1 thread equals 2 threads (fixed gather order).
TEST(Compact, RestartIsBitIdenticalAndThreadIndependent) {
  const auto dir = scratch_dir("compact-restart");
  const auto gen = generate(dir);
  const int N = 1500;
  const std::string steps = " --set compact.max_steps=";
  // Every loop parallel whatever its size, so 2 threads really split this small scene.
  setenv("GOUGE_MIN_PARALLEL_ITEMS", "1", 1);
  setenv("OMP_WAIT_POLICY", "passive", 1); // tests run side by side: do not spin
  for (int threads : {1, 2}) {
    const std::string t = " --threads " + std::to_string(threads);
    const auto whole = compact(dir, gen, "whole" + std::to_string(threads) + ".h5",
                               steps + std::to_string(2 * N) + t);
    const auto half =
        compact(dir, gen, "half" + std::to_string(threads) + ".h5", steps + std::to_string(N) + t);
    const auto rest =
        compact(dir, half, "rest" + std::to_string(threads) + ".h5", steps + std::to_string(N) + t);
    CheckpointInfo i1, i2;
    SCOPED_TRACE("threads " + std::to_string(threads));
    expect_same_state(read_checkpoint(whole, &i1, {}), read_checkpoint(rest, &i2, {}));
  }
  unsetenv("GOUGE_MIN_PARALLEL_ITEMS");
  unsetenv("OMP_WAIT_POLICY");
  CheckpointInfo i1, i2;
  SCOPED_TRACE("1 thread vs 2 threads");
  expect_same_state(read_checkpoint((dir / "whole1.h5").string(), &i1, {}),
                    read_checkpoint((dir / "whole2.h5").string(), &i2, {}));
}

namespace {
/// A bad run: exit 1, one line on stderr naming `expect`, and the output untouched.
void expect_refused(const std::string& args, const std::filesystem::path& dir,
                    const std::string& expect) {
  const auto out = dir / "out.h5";
  {
    std::ofstream f(out);
    f << "previous result";
  }
  auto listing = [&] {
    std::set<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().extension() != ".log") names.insert(e.path().filename().string());
    return names;
  };
  const auto before = listing();
  const RunResult r = run_program("compact", args + " --out " + out.string(), dir);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(expect), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  std::ifstream f(out);
  std::string content((std::istreambuf_iterator<char>(f)), {});
  EXPECT_EQ(content, "previous result");
  EXPECT_EQ(listing(), before) << "no file may be created";
}
} // namespace

TEST(Compact, BadInputIsRefusedWithoutWriting) {
  const auto dir = scratch_dir("compact-bad");
  const auto gen = generate(dir);
  const std::string cfg = "--config " + kConfig;
  expect_refused(cfg + " --in " + gen + " --set compact.normal_stres=1", dir,
                 "[compact] normal_stres: unknown key");
  expect_refused(cfg + " --in " + gen + " --set material.contact_modulus=-1e9", dir,
                 "[material] contact_modulus: must be > 0");
  expect_refused(cfg + " --in " + (dir / "missing.h5").string(), dir, "missing.h5: cannot open");
  // A truncated checkpoint.
  const auto truncated = dir / "truncated.toml.h5";
  std::filesystem::copy_file(gen, truncated);
  std::filesystem::resize_file(truncated, std::filesystem::file_size(truncated) / 2);
  expect_refused(cfg + " --in " + truncated.string(), dir, "truncated");
  std::filesystem::remove(truncated);
  // A checkpoint of a stage compact cannot continue from: its own output is fine, so
  // fake a later stage by writing a shear-stage checkpoint.
  CheckpointInfo info;
  Scene s = read_checkpoint(gen, &info, {});
  info.stage = "shear";
  const auto wrong = dir / "wrong.toml.h5";
  write_checkpoint(wrong.string(), s, info);
  expect_refused(cfg + " --in " + wrong.string(), dir, "stage is 'shear'");
  std::filesystem::remove(wrong);
  // A bad config file on disk.
  const auto bad_cfg = dir / "bad.toml";
  {
    std::ofstream f(bad_cfg);
    f << "[sample]\ncount = 10\ncell_x = 1e-3\ncell_z = 1e-3\ncolour = \"red\"\n";
  }
  expect_refused("--config " + bad_cfg.string() + " --in " + gen, dir,
                 "bad.toml: [sample] colour: unknown key");
}
