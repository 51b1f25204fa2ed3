// generate -> compact -> a short fast shear of configs/test_small.toml (300 spheres) in a
// scratch folder, as far as a test needs: the input of the stage-level tests.
#pragma once

#include "stage_runner.hpp"

#include <gtest/gtest.h>

namespace gouge::testing {

struct StageChain {
  std::filesystem::path dir;
  std::string config;
  std::string generate, compact, shear;
};

/// Shear overrides that reach a (loose) steady state of the small sample in seconds.
inline const char* kFastShear = "--set shear.velocity=0.2 --set plate_servo.gain=10 "
                                "--set shear.min_strain=0.1 --set shear.steady_band=0.2";

/// Runs the chain up to `upto` ("generate", "compact" or "shear") in scratch_dir(name);
/// `sets` (e.g. "--set sample.seed=8") is given to every stage.
inline StageChain stage_chain(const std::string& upto, const std::string& name = "chain",
                              const std::string& sets = "") {
  StageChain c;
  c.dir = scratch_dir(name);
  c.config = source_path("configs/test_small.toml");
  c.generate = (c.dir / "generate.h5").string();
  c.compact = (c.dir / "compact.h5").string();
  c.shear = (c.dir / "shear.h5").string();
  const std::string cfg = "--config " + c.config + " --quiet " + sets + " ";
  EXPECT_EQ(run_program("generate", cfg + "--out " + c.generate, c.dir).exit_code, 0);
  if (upto == "generate") return c;
  EXPECT_EQ(
      run_program("compact", cfg + "--in " + c.generate + " --out " + c.compact, c.dir).exit_code,
      0);
  if (upto == "compact") return c;
  const RunResult r = run_program(
      "shear", cfg + "--in " + c.compact + " --out " + c.shear + " " + kFastShear, c.dir);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return c;
}

} // namespace gouge::testing
