// The pore-pressure-step creep test of the paper, as gouge-inject runs it. From the
// sheared steady state, the shear stress is held at shear_stress_ratio × tau_ss (servo on
// the top plate's x velocity), σ_n at [compact] normal_stress (servo on contacts + fluid).
// 1. Relaxation (relax_max_steps > 0): dry and damped (relax_damping), the shear servo
//    capped at relax_max_velocity, until the interval means of τ and of the plate's x
//    velocity settle at the target and at rest (dem/shear_relaxation.hpp), as the
//    authors' group does before its injections.
// 2. Pressure steps: the pore pressure imposed on the bottom plate's cells rises by
//    pressure_step every steps_per_pressure_step steps from 0, no flux elsewhere, with the
//    semi-implicit DEM-PFV coupling (SI eqs. 8-9), until the layer slips: the rupture
//    trigger fires when the mean slip velocity over a time-series interval exceeds
//    rupture_slip_velocity. Particle rotations are counted from this phase's start.
// Snapshots for analysis: <stem>-start.h5 (P = 0, relaxed), <stem>-creep-<kPa>kPa.h5 (end
// of the pressure levels in snapshot_pressures), <stem>-rupture.h5 (at the trigger).
#pragma once

#include "dem/plate_stress_mean.hpp"
#include "effects/registry.hpp"
#include "effects/stage_loop.hpp"
#include "effects/stage_start.hpp"
#include "pfv/pfv_effect.hpp"

#include <optional>
#include <string>
#include <vector>

namespace gouge {

/// Progress of the test, kept in the scene state as one dataset per value under
/// /inject/<member name>, so a resumed run continues it exactly. Steps and flags (0/1)
/// are stored as numbers, as the other values.
struct InjectProgress {
  /// The member names, which are the keys in /inject.
  static const std::vector<std::string>& keys();
  /// Binds each member to its key (created as 0 when absent).
  explicit InjectProgress(Scene& scene);
  InjectProgress(const InjectProgress&) = delete;
  InjectProgress& operator=(const InjectProgress&) = delete;
  /// Every value 0: a fresh run.
  void reset();

private:
  Scene& scene_; ///< first: the values below are bound through it
  double& value(const std::string& key);

public:
  double& relaxation_start_step;  ///< the stage's first step
  double& relaxation_over;        ///< 1 once the pressure phase has begun
  double& relaxation_settled;     ///< 1 when the relaxation met its criteria
  double& pressure_start_step;    ///< the pressure phase's first step
  double& pressure_start_slip;    ///< m, top plate x at the pressure start
  double& pressure_start_time;    ///< s, at the pressure start
  double& stage_start_slip;       ///< m, top plate x at the stage start
  double& last_row_slip;          ///< m, top plate x at the last time-series row
  double& last_row_time;          ///< s, at the last row
  double& start_snapshot_written; ///< 1 once <stem>-start.h5 is (pending) written
  double& snapshots_written;      ///< count, the start one included
  double& rupture_fired;          ///< 1 once the rupture trigger has fired
  double& critical_pressure;      ///< Pa, imposed pressure at the trigger
  double& rupture_slip;           ///< m, top plate x at the trigger
};

/// The relaxation's effects: the stage's without the fluid (no pressure yet, and the
/// group's protocol relaxes dry), with Cundall damping at relax_damping.
std::vector<std::string> relaxation_effects(const InjectParams& ip);
/// The pressure phase's effects: the stage's, without the fluid in the drained limit
/// (fluid_model = "drained": the pore pressure is the imposed one everywhere).
std::vector<std::string> pressure_phase_effects(const InjectParams& ip);

class InjectionTest {
public:
  /// Reads the steady shear stress the test holds (root attribute tau_ss of the shear
  /// checkpoint, tau_ss_input of a resumed one); starts the progress of a fresh run,
  /// checks a resumed one's. Throws UserError before anything is written.
  InjectionTest(const StageOptions& options, StageStart& start);
  InjectionTest(const InjectionTest&) = delete;
  InjectionTest& operator=(const InjectionTest&) = delete;

  /// True once the relaxation is over (or was never asked for).
  bool relaxed() const;
  /// 1. Runs `effects` until τ settles at the target with the plate at rest, or
  /// relax_max_steps (with a warning); then the pressure phase begins.
  void relax(const std::vector<std::string>& effects);
  /// 2. The pressure steps with `effects` until slip_after_rupture past the trigger, the
  /// next level above max_pressure, or max_steps.
  void run_pressure_steps(const std::vector<std::string>& effects);
  /// The results, the output checkpoint and the published snapshots (finish_stage), the
  /// warnings and the closing line.
  void write(const StageTimer& timer);

private:
  void begin_pressure_phase();
  double level_pressure(std::int64_t k) const;
  double imposed(const Scene& s) const;
  double applied(const Scene& s) const;
  void snapshot(const std::string& tag);
  double fluid_normal_stress(const Scene& s) const;
  pfv::PressureStats pore_pressures(const Scene& s) const;
  std::vector<double> row(const Scene& s);
  void impose(const Scene& s);
  void after_pressure_step(Scene& s);
  bool pressure_phase_done(const Scene& s);
  std::string status(const Scene& s) const;
  void record_slip_onset();
  StageHooks hooks(std::function<bool(const Scene&)> done,
                   std::function<std::string(const Scene&)> status,
                   std::function<void(Scene&)> each_step);

  const StageOptions& options_;
  StageStart& start_;
  const SceneConfig& config_;
  const InjectParams& params_;
  Scene& scene_; ///< first: the values below are bound through it
  double tau_ss_ = 0;
  InjectProgress progress_;
  std::int64_t pressure_start_ = 0; ///< step; set when the pressure phase begins
  bool drained_ = false;
  EffectContext context_;
  CheckpointInfo info_;
  TimeSeries series_;
  PlateStressMean plate_means_;
  double last_velocity_ = 0; ///< m/s, the slip velocity over the last row's interval
  std::optional<Simulation> sim_;
  pfv::PfvEffect* fluid_ = nullptr;
  NormalStressServo* normal_servo_ = nullptr;
  std::vector<double> snapshot_pressures_; ///< Pa, sorted
  std::size_t next_snapshot_ = 0;
  StageOutcome outcome_ = StageOutcome::Done;
};

} // namespace gouge
