// What compact, shear and inject share before their first step and after their last, so
// that a stage's main() is the recipe of its scene: load, list the effects, run, write.
#pragma once

#include "dem/observables.hpp"
#include "effects/simulation.hpp"
#include "io/stage_io.hpp"
#include "io/time_series.hpp"

#include <chrono>
#include <string>
#include <vector>

namespace gouge {

/// A stage's input and the numbers every one of its observables and checkpoints needs.
struct StageStart {
  StageInput in{};           ///< config (with --set), scene (dt chosen), --in's attributes
  double tan_friction = 0;   ///< tan φ of this stage's contact law (sliding contacts)
  double band_exclusion = 0; ///< m: [post] porosity_band_exclusion, or 3 d_max when < 0
  CheckpointInfo info{};     ///< root attributes of every checkpoint the stage writes

  /// The layer's observables (dem/observables.hpp) with this stage's φ and band.
  Observables measure(const Scene& scene) const;
};

/// open_stage (flags, config, --in or the resumable checkpoint, output path), then the
/// time step from the packing ([time] step_factor, SI eq. 3), tan φ and the porosity band
/// of the observables, and the output's root attributes (output_info). Throws UserError
/// before anything is written.
StageStart start_stage(const StageOptions& options, const std::vector<std::string>& accepted_stages,
                       const std::string& stage);

/// Steps and wall time of a stage's run, for its closing line.
class StageTimer {
public:
  explicit StageTimer(const Scene& scene);
  /// Fixes steps() and seconds() at this point of the run.
  void stop(const Scene& scene);
  std::int64_t steps() const { return steps_; }
  double seconds() const { return seconds_; }
  double microseconds_per_step() const;
  double particle_steps_per_second(const Scene& scene) const;

private:
  std::chrono::steady_clock::time_point start_;
  std::int64_t first_step_ = 0;
  std::int64_t steps_ = 0;
  double seconds_ = 0;
};

/// The end of a completed run: every effect's restart state and the time series into the
/// scene, the CSV beside --out, the checkpoint at --out with `info` and the time step
/// (result dt), the pending snapshots published (`snapshot_patterns` as for
/// publish_snapshots; none when empty), then the resumable checkpoint removed.
void finish_stage(const StageOptions& options, Simulation& sim, TimeSeries& series,
                  CheckpointInfo info, const std::vector<std::string>& snapshot_patterns = {});

} // namespace gouge
