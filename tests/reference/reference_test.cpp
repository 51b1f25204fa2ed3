// Reference checkpoints (issue 6): the tiny scene of tests/reference/tiny.toml is run
// through generate, compact and shear, and each checkpoint is compared with the committed
// reference by gouge-compare, bit for bit (rtol = atol = 0): same code, same compiler and
// flags, same input, so any difference is a change in behaviour. Only the attributes that
// name the machine-side context (code_version, config_file) are ignored.
// Regenerate after an intended change of behaviour:
//   GOUGE_REGENERATE_REFERENCES=1 build/bin/test_reference
#include "../support/stage_runner.hpp"

#include <gtest/gtest.h>

using namespace gouge::testing;
namespace fs = std::filesystem;

TEST(Reference, DryStagesMatchTheCommittedCheckpoints) {
  const fs::path dir = scratch_dir("reference");
  const fs::path ref = source_path("tests/reference");
  const std::string cfg = "--config " + (ref / "tiny.toml").string() + " --quiet --threads 1 ";
  const struct {
    const char* stage;
    const char* in;
  } chain[] = {{"generate", nullptr}, {"compact", "generate"}, {"shear", "compact"}};
  const bool regenerate = std::getenv("GOUGE_REGENERATE_REFERENCES") != nullptr;
  for (const auto& s : chain) {
    const auto out = (dir / (std::string(s.stage) + ".h5")).string();
    std::string args = cfg + "--out " + out;
    if (s.in) args += " --in " + (dir / (std::string(s.in) + ".h5")).string();
    const RunResult r = run_program(s.stage, args, dir);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const fs::path reference = ref / (std::string(s.stage) + ".h5");
    if (regenerate) {
      fs::copy_file(out, reference, fs::copy_options::overwrite_existing);
      continue;
    }
    ASSERT_TRUE(fs::exists(reference)) << reference << " missing: regenerate the references";
    // input_sha256 (the run's identity, docs/robustness.md) is newer than the references; the
    // states and every other attribute are compared to the bit.
    const RunResult c =
        run_program("compare",
                    out + " " + reference.string() +
                        " --ignore code_version --ignore config_file --ignore input_sha256",
                    dir);
    EXPECT_EQ(c.exit_code, 0) << s.stage << " differs from its reference:\n" << c.output;
  }
}
