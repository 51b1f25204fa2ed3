// Shared by the post tests: runs the programs of build/bin as a user would, and
// makes a small compacted checkpoint (configs/test_small.toml: 300 spheres).
#pragma once

#include "../support/stage_runner.hpp"
#include "io/checkpoint.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <string>
#include <unistd.h>

namespace gouge::post_test {

using gouge::testing::RunResult;
using gouge::testing::run_program;
using gouge::testing::source_path;
inline const std::string kConfig = source_path("configs/test_small.toml");

/// A fresh folder for the running test.
inline std::filesystem::path scratch_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto d =
      std::filesystem::temp_directory_path() / ("gouge-post-" + std::to_string(::getpid()) + "-" +
                                                info->test_suite_name() + "-" + info->name());
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

/// generate + compact in dir; returns the compact checkpoint's path.
inline std::string compacted(const std::filesystem::path& dir) {
  const auto gen = (dir / "generate.h5").string(), out = (dir / "compact.h5").string();
  RunResult r = run_program("generate", "--config " + kConfig + " --out " + gen + " --quiet", dir);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  r = run_program("compact", "--config " + kConfig + " --in " + gen + " --out " + out + " --quiet",
                  dir);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return out;
}

} // namespace gouge::post_test
