// What every stage does before and after its run: read the config (with --set
// overrides) and the input checkpoint, check the output path, all before any
// output is written; and the root attributes of the output checkpoint.
#pragma once

#include "config/scene_config.hpp"
#include "io/checkpoint.hpp"
#include "io/stage_cli.hpp"

#include <string>
#include <vector>

namespace gouge {

struct StageInput {
  SceneConfig config;
  Scene scene;
  CheckpointInfo input_info; ///< of the --in checkpoint (empty for generate)
};

/// Loads config and input; `accepted_stages` is what --in may come from (empty: no --in).
/// With --resume, the input is instead <out stem>-resume.h5 of this `stage`, which must
/// have been written with the same config. Throws UserError before anything is written.
StageInput open_stage(const StageOptions& options, const std::vector<std::string>& accepted_stages,
                      const std::string& stage = "");

/// Path of the resumable checkpoint of an output: <stem>-resume.h5.
std::string resume_path(const std::string& out);
/// Path of the diagnostic checkpoint of a failed run: <stem>-failed.h5.
std::string failure_path(const std::string& out);

/// Root attributes for a checkpoint this stage writes.
CheckpointInfo output_info(const SceneConfig& config, const std::string& stage);

/// Sibling path of an output: "runs/x/shear.h5" + ".csv" -> "runs/x/shear.csv";
/// with a suffix like "-resume" -> "runs/x/shear-resume.h5".
std::string sibling_path(const std::string& out, const std::string& suffix, const std::string& ext);

} // namespace gouge
