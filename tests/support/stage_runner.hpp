// Runs the stage programs from build/bin in a scratch folder, as a user would. Shared by
// the test folders (tests/support builds the gouge_test_support library, no test program).
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

namespace gouge::testing {

struct RunResult {
  int exit_code = -1;
  std::string output; ///< stdout + stderr
};

inline std::string source_path(const std::string& rel) {
  return std::string(GOUGE_SOURCE_DIR) + "/" + rel;
}

/// A fresh folder under the test temp dir, removed first if it exists. The process id is
/// part of the name: ctest runs each test in its own process, side by side.
inline std::filesystem::path scratch_dir(const std::string& name) {
  auto d = std::filesystem::temp_directory_path() /
           ("gouge-test-" + name + "-" + std::to_string(::getpid()));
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

} // namespace gouge::testing
