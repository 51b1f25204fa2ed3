// HDF5 checkpoints (docs/design.md §4.2): root attributes, /particles, /cell, /plates,
// /contacts, and one group per Scene::state entry (e.g. /fluid). Writes go to a
// temporary file in the same folder, renamed into place.
#pragma once

#include "core/code_version.hpp"
#include "core/scene.hpp"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace gouge {

/// 2: restart state under named keys, one dataset per value (/inject/rupture_fired,
/// /fluid/solve_step, ...; core/restart_state.hpp). 1 kept them in positional arrays
/// (/inject/progress, /fluid/steps, ...), and is refused (kRefusedSchemaHelp).
inline constexpr int kSchemaVersion = 2;
/// What the reader tells the user to do with a file of an older schema.
inline constexpr const char* kRefusedSchemaHelp =
    "rerun the stage that wrote it with this gouge (without --resume for a -resume.h5)";

struct CheckpointInfo {
  int schema_version = kSchemaVersion;
  std::string stage;       ///< "generate", "compact", "shear", "inject", ...
  std::int64_t step = 0;   ///< copied from Scene::clock on write
  double time = 0;         ///< s, copied from Scene::clock on write
  std::string config_toml; ///< the config file verbatim
  std::string config_sha256;
  std::string code_version = gouge::code_version();
  /// Further numeric root attributes: tau_ss, mu_ss, porosity_ss, critical_pressure, dt, ...
  std::map<std::string, double> results;
  /// Further string root attributes: config_overrides, snapshot label, ...
  std::map<std::string, std::string> labels;
};

/// Writes atomically (temp file + rename). Only touching contacts are written.
/// Throws UserError when the folder cannot be written.
void write_checkpoint(const std::string& path, const Scene& scene, const CheckpointInfo& info);

/// Reads a checkpoint. `accepted_stages` empty = any stage. Throws UserError with
/// "<path>: <what>" for a missing or truncated file, a missing dataset
/// ("<path>: /particles/radius: missing"), a wrong schema version or a wrong stage.
/// Schema 1 files are refused, not converted: "<path>: schema_version is 1 (restart state
/// in positional arrays), this gouge reads 2: <kRefusedSchemaHelp>".
/// Contacts are restored with touching = true; forces and torques are zero.
Scene read_checkpoint(const std::string& path, CheckpointInfo* info,
                      const std::vector<std::string>& accepted_stages);

} // namespace gouge
