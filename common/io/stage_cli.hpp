// The command line shared by every program (docs/design.md §4.1): --config, --in,
// --out, --set (repeatable), --threads, --quiet, --resume, --help; and the
// mapping of errors to exit codes (1 user error, 2 numerical failure, 130 interrupted).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace gouge {

/// A program's own verdict with its own exit code (gouge-compare: 1 = the files differ),
/// printed by run_stage as "<program>: <what>".
struct ExitStatus : std::runtime_error {
  int code;
  ExitStatus(int exit_code, const std::string& what) : std::runtime_error(what), code(exit_code) {}
};

struct StageOptions {
  std::string config;           ///< --config FILE.toml
  std::string in;               ///< --in FILE.h5
  std::string out;              ///< --out FILE.h5 (post: DIR)
  std::vector<std::string> set; ///< --set section.key=value
  int threads = 0;              ///< --threads N; 0 = OpenMP default
  bool quiet = false;           ///< --quiet: no progress lines
  bool resume = false;          ///< --resume: continue from the newest resumable checkpoint
};

/// Written with designated initialisers ({.program = ..., .has_resume = true}); every
/// member has a default, so one may be left out.
struct StageSpec {
  std::string program{};     ///< "gouge-compact"
  std::string description{}; ///< one line for --help
  bool needs_config = true;
  bool needs_in = true;
  bool needs_out = true;
  bool has_resume = false;
  /// Extra flags of this program, added to the CLI11 app before parsing.
  std::function<void(CLI::App&)> extra_flags{};
  /// Exit code of a user error (bad flag, file, config): 1, but 2 for gouge-compare, whose
  /// 1 means "the files differ".
  int user_error_exit = 1;
};

/// Parses the flags, sets the thread count, installs the SIGINT/SIGTERM flag,
/// runs body and maps exceptions to exit codes with a one-line message on stderr.
int run_stage(int argc, char** argv, const StageSpec& spec,
              const std::function<void(const StageOptions&)>& body);

/// True once SIGINT or SIGTERM has been received (polled at step boundaries).
bool interrupt_requested();
/// Sends this process SIGINT (through the real signal path) and waits until the flag is
/// set: the deterministic Ctrl-C of GOUGE_TEST_INTERRUPT_STEP.
void request_interrupt_for_test();

/// Throws UserError "<flag> <path>: ..." unless the input file exists and is readable.
void require_input_file(const std::string& flag, const std::string& path);
/// What a run may write, for the checks of an output path.
struct OutputFiles {
  std::vector<std::string> inputs;   ///< files the run reads: none of them may be written
  std::vector<std::string> siblings; ///< written beside the output as <stem><sibling>
                                     ///< (fnmatch patterns: "-resume.h5", "-creep-*.h5", ".csv")
  std::string extension;             ///< the output's required extension ("" = any)
  std::string flag;                  ///< the flag that names the output ("" = "--out")
};

/// Throws UserError unless `path` names a file (not '', not a folder, not "dir/"), with the
/// extension asked for, and neither it nor any sibling is one of the inputs. Writes nothing.
void check_output_path(const std::string& path, const OutputFiles& files);
/// check_output_path, then the folder: it must exist (it is created when create_dirs is
/// true, and removed again if the run then ends on a user error while still empty) and be
/// writable (a probe file is created and removed). All before the run's first step.
void prepare_output_path(const std::string& path, const OutputFiles& files, bool create_dirs);

} // namespace gouge
