// Error kinds and the exit codes the programs map them to (docs/design.md §4.1).
#pragma once

#include <stdexcept>
#include <string>

namespace gouge {

/// Bad input from the user: config, flags, checkpoint. Exit 1, nothing written.
struct UserError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The simulation itself failed (NaN, runaway, failed factorization). Exit 2.
struct NumericalError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// SIGINT / SIGTERM was received; a resumable checkpoint is written. Exit 130.
struct Interrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline constexpr int kExitOk = 0;
inline constexpr int kExitUserError = 1;
inline constexpr int kExitNumericalError = 2;
inline constexpr int kExitInterrupted = 130;

} // namespace gouge
