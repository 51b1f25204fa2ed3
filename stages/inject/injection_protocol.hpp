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

/// Progress of the test kept in the scene state, so a resumed run continues it exactly.
struct InjectState {
  static constexpr std::size_t kSize = 14;
  std::vector<double>& v;
  explicit InjectState(Scene& s) : v(s.state["inject"]["progress"].real) {}
  // 0 pressure start step, 1 slip at the stage start, 2 fired (0/1), 3 critical pressure,
  // 4 slip at trigger, 5 slip at the last row, 6 time at the last row, 7 snapshots written
  // (count), 8 started (0/1), 9 relaxation over (0/1), 10 relaxation start step,
  // 11 relaxation settled (0/1), 12 plate position at the pressure start, 13 its time
  double& start_step() { return v[0]; }
  double& start_slip() { return v[1]; }
  double& fired() { return v[2]; }
  double& critical_pressure() { return v[3]; }
  double& trigger_slip() { return v[4]; }
  double& row_slip() { return v[5]; }
  double& row_time() { return v[6]; }
  double& snapshots() { return v[7]; }
  double& started() { return v[8]; }
  double& relaxed() { return v[9]; }
  double& relax_start_step() { return v[10]; }
  double& relax_settled() { return v[11]; }
  double& pressure_start_slip() { return v[12]; }
  double& pressure_start_time() { return v[13]; }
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
  bool relaxed();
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
  double level_pressure(std::int64_t k);
  double imposed(const Scene& s);
  double applied(const Scene& s);
  void snapshot(const std::string& tag);
  double fluid_normal_stress(const Scene& s) const;
  pfv::PressureStats pore_pressures(const Scene& s);
  std::vector<double> row(const Scene& s);
  void impose(const Scene& s);
  void after_pressure_step(Scene& s);
  bool pressure_phase_done(const Scene& s);
  std::string status(const Scene& s);
  void record_slip_onset();
  StageHooks hooks(std::function<bool(const Scene&)> done,
                   std::function<std::string(const Scene&)> status,
                   std::function<void(Scene&)> each_step);

  const StageOptions& options_;
  StageStart& start_;
  const SceneConfig& config_;
  const InjectParams& params_;
  Scene& scene_;
  double tau_ss_ = 0;
  InjectState progress_;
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
