// The run loop every stage shares: steps the simulation, writes a time-series row
// every csv_interval steps, evaluates the stage's stop test every check_interval
// steps, prints progress, writes resumable checkpoints, stops at max_steps, and
// handles SIGINT/SIGTERM (resumable checkpoint, exit 130) and numerical failure
// (diagnostic checkpoint beside the output, exit 2).
#pragma once

#include "config/scene_config.hpp"
#include "effects/simulation.hpp"
#include "io/checkpoint.hpp"
#include "io/stage_cli.hpp"
#include "io/time_series.hpp"

#include <functional>
#include <string>

namespace gouge {

struct StageLoopSettings {
  std::string stage;                 ///< "compact", "shear", ...
  std::string out;                   ///< final output checkpoint path
  std::int64_t max_steps = 0;        ///< guard counted from the stage start; 0 = none
  std::int64_t csv_interval = 1000;  ///< steps between rows
  std::int64_t check_interval = 100; ///< steps between stop tests
  std::int64_t checkpoint_every = 0; ///< steps between resumable checkpoints; 0 = none
  double max_speed = 100.0;          ///< m/s; a faster particle is a numerical failure
  bool quiet = false;
  double progress_interval = 2.0; ///< s of wall time
  bool resuming = false;          ///< continue a run from its resumable checkpoint
};

/// The settings of a stage's loop from the flags and [output]; check_interval 0 = the
/// CSV interval.
StageLoopSettings stage_loop_settings(const std::string& stage, const StageOptions& options,
                                      const OutputParams& output, std::int64_t max_steps,
                                      std::int64_t checkpoint_every,
                                      std::int64_t check_interval = 0);

enum class StageOutcome { Done, MaxSteps };

struct StageHooks {
  /// One time-series row for the current state (columns of the TimeSeries).
  std::function<std::vector<double>(const Scene&)> row;
  /// True when the stage has reached its goal (evaluated every check_interval steps).
  std::function<bool(const Scene&)> done;
  /// Short text for the progress line.
  std::function<std::string(const Scene&)> status;
  /// Called after every step (e.g. to accumulate interval means); may be empty.
  std::function<void(Scene&)> each_step;
};

/// Runs until done() or max_steps. `info` is the base of every checkpoint written.
/// The stage's first step is kept in scene.state["stage"], so a resumed run counts
/// max_steps from the same start; a run that is not resuming starts the count afresh.
StageOutcome run_stage_loop(Simulation& sim, TimeSeries& series, const StageLoopSettings& settings,
                            const CheckpointInfo& info, const StageHooks& hooks);

} // namespace gouge
