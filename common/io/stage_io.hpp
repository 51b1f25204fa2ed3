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
  std::string input_sha256;  ///< of the --in file (empty for generate)
};

/// Suffix of a snapshot written during a run and renamed into place when the run
/// completes: a run that never finishes leaves the last finished run's set whole.
inline constexpr const char* kPendingSuffix = ".pending";

/// The files a stage writes beside its --out, as patterns for OutputFiles::siblings.
std::vector<std::string> stage_siblings(const std::string& stage);

/// Checks --out (prepare_output_path, with every file the stage writes), loads config and
/// input (read_checkpoint validates every value; the packing's overlaps are checked against
/// [time] max_overlap_ratio); `accepted_stages` is what --in may come from (empty: no --in).
/// With --resume, the input is instead <out stem>-resume.h5 of this `stage`, which must
/// have been written with the same config from the same --in (input_sha256). Throws
/// UserError before anything is written.
StageInput open_stage(const StageOptions& options, const std::vector<std::string>& accepted_stages,
                      const std::string& stage = "");

/// Path of the resumable checkpoint of an output: <stem>-resume.h5.
std::string resume_path(const std::string& out);
/// Path of the diagnostic checkpoint of a failed run: <stem>-failed.h5.
std::string failure_path(const std::string& out);

/// Snapshots (inject's start, creep and rupture checkpoints) are written as
/// pending_path(<final name>) during a run, and published together when it completes.
std::string pending_path(const std::string& path);
/// Final names of the pending snapshots beside `out` (<stem>-*.h5.pending), sorted.
std::vector<std::string> pending_snapshots(const std::string& out);
/// Removes the pending snapshots beside `out` (a fresh run's start: a killed run's leftovers).
void discard_pending_snapshots(const std::string& out);
/// Renames the pending snapshots into place, and removes the snapshots beside `out`
/// matching `patterns` ("-creep-*.h5", ...) that this run did not write.
void publish_snapshots(const std::string& out, const std::vector<std::string>& patterns);

/// Root attributes for a checkpoint this stage writes.
CheckpointInfo output_info(const SceneConfig& config, const std::string& stage);
/// The same, with the label input_sha256 of the run's --in (the identity of a run is its
/// config_sha256 and its input_sha256: the same pair gives the same bits).
CheckpointInfo output_info(const StageInput& in, const std::string& stage);

/// Sibling path of an output: "runs/x/shear.h5" + ".csv" -> "runs/x/shear.csv";
/// with a suffix like "-resume" -> "runs/x/shear-resume.h5".
std::string sibling_path(const std::string& out, const std::string& suffix, const std::string& ext);

} // namespace gouge
