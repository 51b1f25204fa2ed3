// Shared by the post tests: runs the programs of build/bin as a user would, and
// makes a small compacted checkpoint (configs/test_small.toml: 300 spheres).
#pragma once

#include "io/checkpoint.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <string>
#include <unistd.h>

namespace gouge::post_test {

struct RunResult {
  int exit_code = -1;
  std::string output; ///< stdout + stderr
};

inline std::string source_path(const std::string& rel) {
  return std::string(GOUGE_SOURCE_DIR) + "/" + rel;
}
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

/// Runs `gouge-<program> <args>` and captures its output.
inline RunResult run_program(const std::string& program, const std::string& args,
                             const std::filesystem::path& dir) {
  const auto log = dir / (program + ".log");
  const std::string cmd = std::string(GOUGE_BIN_DIR) + "/gouge-" + program + " " + args + " > " +
                          log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(log);
  std::stringstream s;
  s << in.rdbuf();
  r.output = s.str();
  return r;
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
