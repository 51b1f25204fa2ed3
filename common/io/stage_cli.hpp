// The command line shared by every program (docs/design.md §4.1): --config, --in,
// --out, --set (repeatable), --threads, --quiet, --resume, --help; and the
// mapping of errors to exit codes (1 user error, 2 numerical failure, 130 interrupted).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace gouge {

struct StageOptions {
  std::string config;           ///< --config FILE.toml
  std::string in;               ///< --in FILE.h5
  std::string out;              ///< --out FILE.h5 (post: DIR)
  std::vector<std::string> set; ///< --set section.key=value
  int threads = 0;              ///< --threads N; 0 = OpenMP default
  bool quiet = false;           ///< --quiet: no progress lines
  bool resume = false;          ///< --resume: continue from the newest resumable checkpoint
};

struct StageSpec {
  std::string program;     ///< "gouge-compact"
  std::string description; ///< one line for --help
  bool needs_config = true;
  bool needs_in = true;
  bool needs_out = true;
  bool has_resume = false;
  /// Extra flags of this program, added to the CLI11 app before parsing.
  std::function<void(CLI::App&)> extra_flags;
};

/// Parses the flags, sets the thread count, installs the SIGINT/SIGTERM flag,
/// runs body and maps exceptions to exit codes with a one-line message on stderr.
int run_stage(int argc, char** argv, const StageSpec& spec,
              const std::function<void(const StageOptions&)>& body);

/// True once SIGINT or SIGTERM has been received (polled at step boundaries).
bool interrupt_requested();

/// Throws UserError "<flag> <path>: ..." unless the input file exists and is readable.
void require_input_file(const std::string& flag, const std::string& path);
/// Throws UserError unless the output's folder exists (it is not created silently
/// unless create is true) and the path is not the input.
void prepare_output_path(const std::string& path, const std::string& input, bool create_dirs);

} // namespace gouge
