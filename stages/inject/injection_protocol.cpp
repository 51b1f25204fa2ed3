#include "injection_protocol.hpp"

#include "core/errors.hpp"
#include "core/restart_state.hpp"
#include "dem/analysis_slip_onset.hpp"
#include "dem/plate_control.hpp"
#include "dem/shear_relaxation.hpp"
#include "effects/stage_context.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace gouge {

namespace {

std::vector<std::string> without(const std::vector<std::string>& names,
                                 std::initializer_list<std::string_view> left_out) {
  std::vector<std::string> kept;
  for (const auto& n : names)
    if (std::find(left_out.begin(), left_out.end(), n) == left_out.end()) kept.push_back(n);
  return kept;
}

/// The steady shear stress the test holds a fraction of: it must be one.
double input_shear_stress(const StageOptions& o, const StageStart& start) {
  const std::string tau_key = o.resume ? "tau_ss_input" : "tau_ss";
  const std::string file = o.resume ? resume_path(o.out) : o.in;
  if (!start.in.input_info.results.contains(tau_key))
    throw UserError(file + ": root attribute " + tau_key +
                    " is missing (not a steady-state shear checkpoint?)");
  const double tau_ss = start.in.input_info.results.at(tau_key);
  if (!(tau_ss > 0) || !std::isfinite(tau_ss))
    throw UserError(file + ": attribute " + tau_key + " is " + std::to_string(tau_ss) +
                    ", must be finite and > 0 (the shear stress the test holds)");
  return tau_ss;
}

/// The scene, after checking that a resumed run's checkpoint holds every value of the
/// progress, each as one number (a damaged file, or one of another gouge-inject, may not).
Scene& resumed_progress(const StageOptions& o, Scene& scene) {
  if (!o.resume) return scene;
  const auto group = scene.state.find("inject");
  const StateGroup none;
  for (const std::string& key : InjectProgress::keys()) {
    try {
      state_value(group == scene.state.end() ? none : group->second, "inject", key);
    } catch (const UserError& e) {
      throw UserError(resume_path(o.out) + ": " + e.what() +
                      " (not the progress of this gouge-inject); run without --resume");
    }
  }
  return scene;
}

} // namespace

const std::vector<std::string>& InjectProgress::keys() {
  static const std::vector<std::string> k = {
      "relaxation_start_step",  "relaxation_over",     "relaxation_settled",
      "pressure_start_step",    "pressure_start_slip", "pressure_start_time",
      "stage_start_slip",       "last_row_slip",       "last_row_time",
      "start_snapshot_written", "snapshots_written",   "rupture_fired",
      "critical_pressure",      "rupture_slip"};
  return k;
}

InjectProgress::InjectProgress(Scene& s)
    : scene_(s), relaxation_start_step(value("relaxation_start_step")),
      relaxation_over(value("relaxation_over")), relaxation_settled(value("relaxation_settled")),
      pressure_start_step(value("pressure_start_step")),
      pressure_start_slip(value("pressure_start_slip")),
      pressure_start_time(value("pressure_start_time")),
      stage_start_slip(value("stage_start_slip")), last_row_slip(value("last_row_slip")),
      last_row_time(value("last_row_time")),
      start_snapshot_written(value("start_snapshot_written")),
      snapshots_written(value("snapshots_written")), rupture_fired(value("rupture_fired")),
      critical_pressure(value("critical_pressure")), rupture_slip(value("rupture_slip")) {}

double& InjectProgress::value(const std::string& key) {
  return state_value(scene_, "inject", key);
}

void InjectProgress::reset() {
  for (const std::string& key : keys())
    value(key) = 0;
}

std::vector<std::string> relaxation_effects(const InjectParams& ip) {
  std::vector<std::string> names = without(ip.effects, {"pfv", "damping"});
  if (ip.relax_damping > 0) names.push_back("damping");
  return names;
}

std::vector<std::string> pressure_phase_effects(const InjectParams& ip) {
  return ip.fluid_model == "drained" ? without(ip.effects, {"pfv"}) : ip.effects;
}

InjectionTest::InjectionTest(const StageOptions& options, StageStart& start)
    : options_(options), start_(start), config_(start.in.config), params_(config_.inject),
      scene_(start.in.scene), tau_ss_(input_shear_stress(options, start)),
      progress_(resumed_progress(options, scene_)), drained_(params_.fluid_model == "drained"),
      context_(stage_context(config_, scene_, "inject", tau_ss_)), info_(start.info),
      series_({{"step", "1"},
               {"time", "s"},
               {"imposed_pressure", "Pa"},
               {"mean_pore_pressure", "Pa"},
               {"max_pore_pressure", "Pa"},
               {"min_pore_pressure", "Pa"},
               {"normal_stress", "Pa"},
               {"effective_normal_stress", "Pa"},
               {"shear_stress", "Pa"},
               {"friction", "1"},
               {"slip", "m"},
               {"slip_velocity", "m/s"},
               {"porosity_gap", "1"},
               {"porosity_free_particles", "1"},
               {"thickness", "m"},
               {"contacts", "1"},
               {"sliding_contacts", "1"},
               {"kinetic_energy", "J"},
               {"relaxing", "1"},
               {"fluid_solve_time", "s", true}}),
      plate_means_(scene_) {
  if (!options.resume) {
    scene_.state.erase("fluid");
    progress_.reset();
    progress_.relaxation_start_step = double(scene_.clock.step);
    progress_.stage_start_slip = scene_.plates[kTop].position.x();
    progress_.last_row_slip = progress_.stage_start_slip;
    progress_.last_row_time = scene_.clock.time;
    if (params_.relax_max_steps == 0) begin_pressure_phase();
  }
  pressure_start_ = static_cast<std::int64_t>(progress_.pressure_start_step);
  info_.results["tau_ss_input"] = tau_ss_;
  info_.results["shear_stress_target"] = params_.shear_stress_ratio * tau_ss_;
  if (options.resume) series_.restore(scene_);
}

bool InjectionTest::relaxed() const {
  return progress_.relaxation_over != 0;
}

// The pressure phase begins here: rotations are accumulated from the injection start
// (SI §2.2), the pressure levels and the trigger count from this step.
void InjectionTest::begin_pressure_phase() {
  for (auto& r : scene_.particles.rotation)
    r.setZero();
  progress_.relaxation_over = 1;
  progress_.pressure_start_step = double(scene_.clock.step);
  progress_.pressure_start_slip = scene_.plates[kTop].position.x();
  progress_.pressure_start_time = scene_.clock.time;
}

// No pressure before the pressure phase (the relaxation's rows report 0).
double InjectionTest::level_pressure(std::int64_t k) const {
  return progress_.relaxation_over == 0
             ? 0.0
             : double(k / params_.steps_per_pressure_step) * params_.pressure_step;
}

// The pressure the next step will impose (set after each step for the next one) ...
double InjectionTest::imposed(const Scene& s) const {
  return level_pressure(s.clock.step - pressure_start_);
}

// ... and the one the last step imposed: the state at step k (its row, its slip
// velocity, a trigger that fires on it) was computed under this one. They differ on
// the first step of a new level, where the state has not yet felt the new pressure.
double InjectionTest::applied(const Scene& s) const {
  return level_pressure(std::max<std::int64_t>(s.clock.step - pressure_start_ - 1, 0));
}

// Snapshots are pending until the run completes (stage_io.hpp): a killed or failed run
// leaves the last finished run's set as it was.
void InjectionTest::snapshot(const std::string& tag) {
  const std::string path = sibling_path(options_.out, "-" + tag, ".h5");
  CheckpointInfo i = info_;
  i.labels["snapshot"] = tag;
  i.results["imposed_pressure"] = applied(scene_);
  sim_->save_state();
  series_.save(scene_); // the injection's rows so far, resumed or not
  write_checkpoint(pending_path(path), scene_, i);
  progress_.snapshots_written += 1;
}

// Effective normal stress on the top plate: total minus the fluid's share (on the
// plate face and on the glued particles).
double InjectionTest::fluid_normal_stress(const Scene& s) const {
  if (!fluid_) return 0.0; // the relaxation is dry
  double f = fluid_->plate_forces()[kTop].y();
  const auto pf = fluid_->particle_forces();
  for (std::size_t p = 0; p < s.particles.size(); ++p)
    if (s.particles.group[p] == static_cast<int>(Group::TopPlate) && p < pf.size()) f += pf[p].y();
  return f / s.cell.area();
}

// The pore pressures: the fluid's, the imposed one (drained), none (relaxing).
pfv::PressureStats InjectionTest::pore_pressures(const Scene& s) const {
  pfv::PressureStats ps{};
  if (fluid_) return fluid_->pressure_stats();
  if (drained_ && progress_.relaxation_over != 0) ps.mean = ps.max = ps.min = applied(s);
  return ps;
}

std::vector<double> InjectionTest::row(const Scene& s) {
  const Observables ob = start_.measure(s);
  const auto [sigma, tau] = plate_means_.take(s);
  // Drained: the plate's force is the contacts' alone, sigma_n - P.
  const double effective = drained_ ? sigma : sigma - fluid_normal_stress(s);
  const double total = drained_ ? sigma + applied(s) : sigma;
  const double slip = s.plates[kTop].position.x() - progress_.stage_start_slip;
  const double dt_row = s.clock.time - progress_.last_row_time;
  last_velocity_ = dt_row > 0 ? (s.plates[kTop].position.x() - progress_.last_row_slip) / dt_row
                              : s.plates[kTop].velocity.x();
  progress_.last_row_slip = s.plates[kTop].position.x();
  progress_.last_row_time = s.clock.time;
  const auto ps = pore_pressures(s);
  return {double(s.clock.step),
          s.clock.time,
          applied(s),
          ps.mean,
          ps.max,
          ps.min,
          total,
          effective,
          tau,
          effective > 0 ? tau / effective : 0,
          slip,
          last_velocity_,
          ob.porosity_gap,
          ob.porosity_free_particles,
          ob.gap,
          double(ob.contacts + ob.plate_contacts),
          double(ob.sliding),
          ob.kinetic_energy,
          progress_.relaxation_over == 0 ? 1.0 : 0.0,
          fluid_ ? fluid_->timings().solve : 0.0};
}

StageHooks InjectionTest::hooks(std::function<bool(const Scene&)> done,
                                std::function<std::string(const Scene&)> status,
                                std::function<void(Scene&)> each_step) {
  return {[this](const Scene& s) { return row(s); }, std::move(done), std::move(status),
          std::move(each_step)};
}

void InjectionTest::relax(const std::vector<std::string>& effects) {
  // Dry and damped, the shear servo capped: τ settles at the target with the plate at
  // rest before any pressure is imposed (dem/shear_relaxation.hpp).
  SceneConfig relax_cfg = config_;
  relax_cfg.shear_stress_servo.max_velocity =
      std::min(config_.shear_stress_servo.max_velocity, params_.relax_max_velocity);
  EffectContext relax_context = stage_context(relax_cfg, scene_, "inject", tau_ss_);
  relax_context.damping.coefficient = params_.relax_damping;
  Simulation relaxation(scene_, build_effects(effects, relax_context, "[inject] effects"));
  const double target = params_.shear_stress_ratio * tau_ss_;
  ShearRelaxation settling(scene_, {target, params_.relax_tolerance, params_.relax_plate_velocity});
  ShearRelaxationInterval last;
  auto settled = [&](const Scene&) {
    last = settling.take();
    return last.settled;
  };
  auto relax_status = [&](const Scene&) {
    char b[160];
    std::snprintf(b, sizeof b, "relaxing: <tau>/target - 1 = %.2e, <v_x> = %.2e m/s",
                  last.relative_error, last.mean_plate_velocity);
    return std::string(b);
  };
  auto relax_step = [&](Scene& s) {
    plate_means_.accumulate(s);
    settling.accumulate(s);
  };
  const StageLoopSettings rls =
      stage_loop_settings("inject-relaxation", options_, config_.output, params_.relax_max_steps,
                          params_.checkpoint_every, params_.relax_check_interval);
  const StageOutcome r =
      run_stage_loop(relaxation, series_, rls, info_, hooks(settled, relax_status, relax_step));
  if (series_.at(series_.rows() - 1, "step") != double(scene_.clock.step))
    series_.add_row(row(scene_)); // the relaxation's last row: the pressure start
  relaxation.save_state(); // the servos' integrals, which the pressure phase's servos take up
  progress_.relaxation_settled = r == StageOutcome::Done ? 1 : 0;
  if (r != StageOutcome::Done)
    std::fprintf(stderr,
                 "gouge-inject: warning: the relaxation did not settle within "
                 "[inject] relax_max_steps = %lld (last interval: <tau>/target - 1 = %.2e, "
                 "<v_x> = %.2e m/s); the pressure steps start anyway\n",
                 static_cast<long long>(params_.relax_max_steps), last.relative_error,
                 last.mean_plate_velocity);
  begin_pressure_phase();
}

// The pressure the next step imposes: on the bottom plate's cells, or (drained) as the
// normal servo's target sigma_n - P.
void InjectionTest::impose(const Scene& s) {
  if (fluid_) fluid_->set_plate_pressure(kBottom, imposed(s));
  if (drained_) normal_servo_->set_target(config_.compact.normal_stress - imposed(s));
}

void InjectionTest::after_pressure_step(Scene& s) {
  plate_means_.accumulate(s);
  const std::int64_t k = s.clock.step - pressure_start_;
  // The last step of a pressure level holding a snapshot pressure: the creep state.
  if (next_snapshot_ < snapshot_pressures_.size() && k % params_.steps_per_pressure_step == 0 &&
      k > 0 && level_pressure(k - 1) >= snapshot_pressures_[next_snapshot_]) {
    char tag[64];
    std::snprintf(tag, sizeof tag, "creep-%.0fkPa", level_pressure(k - 1) / 1e3);
    snapshot(tag);
    while (next_snapshot_ < snapshot_pressures_.size() &&
           snapshot_pressures_[next_snapshot_] <= level_pressure(k - 1))
      ++next_snapshot_;
  }
  impose(s);
}

bool InjectionTest::pressure_phase_done(const Scene& s) {
  const double p = applied(s);
  // Armed once the first pressure level is over (the start of the test, where the plate
  // leaves its shear velocity for the servo's, is not a rupture).
  const bool armed = s.clock.step - pressure_start_ >= params_.steps_per_pressure_step;
  if (progress_.rupture_fired == 0 && armed && last_velocity_ > params_.rupture_slip_velocity) {
    progress_.rupture_fired = 1;
    progress_.critical_pressure = p;
    progress_.rupture_slip = s.plates[kTop].position.x();
    snapshot("rupture");
    if (!options_.quiet)
      std::fprintf(stderr,
                   "[inject] rupture trigger at step %lld: imposed P = %.4g Pa, slip "
                   "velocity %.3g m/s\n",
                   static_cast<long long>(s.clock.step), p, last_velocity_);
  }
  if (progress_.rupture_fired != 0)
    return s.plates[kTop].position.x() - progress_.rupture_slip >= params_.slip_after_rupture;
  return imposed(s) > params_.max_pressure; // the next level would pass it
}

std::string InjectionTest::status(const Scene& s) const {
  const auto ps = pore_pressures(s);
  char b[200];
  std::snprintf(b, sizeof b, "P=%.4g Pa  mean p=%.4g Pa  slip=%.3g m  v=%.3g m/s", applied(s),
                ps.mean, s.plates[kTop].position.x() - progress_.stage_start_slip,
                s.plates[kTop].velocity.x());
  return std::string(b);
}

void InjectionTest::run_pressure_steps(const std::vector<std::string>& effects) {
  pressure_start_ = static_cast<std::int64_t>(progress_.pressure_start_step);
  sim_.emplace(scene_, build_effects(effects, context_, "[inject] effects"));
  fluid_ = sim_->find<pfv::PfvEffect>();
  normal_servo_ = sim_->find<NormalStressServo>();
  if (drained_ && !normal_servo_)
    throw UserError(config_.file + ": [inject] fluid_model = \"drained\" holds sigma_n - P with "
                                   "the normal servo: effects must list \"plate_servo\"");
  impose(scene_);
  if (fluid_) fluid_->set_no_flux(kTop);
  if (progress_.start_snapshot_written == 0) {
    discard_pending_snapshots(options_.out);
    snapshot("start");
    progress_.start_snapshot_written = 1;
  }
  snapshot_pressures_ = params_.snapshot_pressures;
  std::sort(snapshot_pressures_.begin(), snapshot_pressures_.end());
  // Skip the creep snapshots a resumed run already wrote (the start one is first).
  next_snapshot_ = std::min<std::size_t>(
      snapshot_pressures_.size(), std::size_t(std::max(0.0, progress_.snapshots_written - 1)));
  const StageLoopSettings ls = stage_loop_settings("inject", options_, config_.output,
                                                   params_.max_steps, params_.checkpoint_every);
  outcome_ = run_stage_loop(*sim_, series_, ls, info_,
                            hooks([this](const Scene& s) { return pressure_phase_done(s); },
                                  [this](const Scene& s) { return status(s); },
                                  [this](Scene& s) { after_pressure_step(s); }));
}

/// The onset of fast slip read from the whole series (a resumed run has it all): the
/// pressure at fixed slip velocities, and where the velocity leaves the creep by a factor
/// kOnsetFactor (dem/analysis_slip_onset.hpp). Attributes are left out when not reached.
void InjectionTest::record_slip_onset() {
  constexpr double kOnsetFactor = 10;
  InjectionRows rows;
  // The pressure phase's rows, from the relaxation's last row (the pressure start) on.
  std::size_t first = 0;
  for (std::size_t r = 0; r < series_.rows(); ++r)
    if (series_.at(r, "relaxing") != 0) first = r;
  for (std::size_t r = first; r < series_.rows(); ++r) {
    rows.time.push_back(series_.at(r, "time"));
    rows.imposed_pressure.push_back(series_.at(r, "imposed_pressure"));
    rows.mean_pore_pressure.push_back(series_.at(r, "mean_pore_pressure"));
    rows.slip_velocity.push_back(series_.at(r, "slip_velocity"));
  }
  if (rows.time.empty()) return;
  for (const auto& [name, v] : {std::pair{"critical_pressure_at_v0.05", 0.05},
                                {"critical_pressure_at_v0.1", 0.1},
                                {"critical_pressure_at_v0.2", 0.2}}) {
    const SlipOnset t = slip_at_threshold(rows, v);
    if (t.found) info_.results[name] = t.imposed_pressure;
  }
  const SlipOnset o = slip_onset(rows, kOnsetFactor);
  info_.labels["onset_definition"] =
      "slip velocity above " + std::to_string(int(kOnsetFactor)) +
      " x the creep velocity (median of the completed levels' mean slip velocities), log v "
      "interpolated between rows; pressures at that time";
  if (!o.found) return;
  info_.results["onset_pore_pressure"] = o.mean_pore_pressure;
  info_.results["onset_imposed_pressure"] = o.imposed_pressure;
  info_.results["onset_time"] = o.time - rows.time.front();
  info_.results["onset_creep_velocity"] = o.creep_velocity;
}

void InjectionTest::write(const StageTimer& timer) {
  if (progress_.rupture_fired != 0)
    info_.results["critical_pressure"] = progress_.critical_pressure;
  record_slip_onset();
  const double slip = scene_.plates[kTop].position.x() - progress_.stage_start_slip;
  info_.results["final_imposed_pressure"] = applied(scene_);
  info_.results["slip"] = slip;
  info_.results["relaxation_steps"] =
      progress_.pressure_start_step - progress_.relaxation_start_step;
  info_.results["relaxation_settled"] = progress_.relaxation_settled;
  info_.results["relaxation_slip"] = progress_.pressure_start_slip - progress_.stage_start_slip;
  info_.results["pressure_start_time"] = progress_.pressure_start_time;
  std::string files;
  for (const auto& f : pending_snapshots(options_.out))
    files += (files.empty() ? "" : ";") + f;
  info_.labels["snapshots_this_run"] = files;
  finish_stage(options_, *sim_, series_, info_, {"-start.h5", "-creep-*.h5", "-rupture.h5"});

  const bool fired = progress_.rupture_fired != 0;
  if (!fired)
    std::fprintf(stderr, "gouge-inject: warning: no rupture before %s (imposed P = %.4g Pa)\n",
                 outcome_ == StageOutcome::MaxSteps ? "max_steps" : "max_pressure",
                 applied(scene_));
  if (options_.quiet) return;
  const double critical = fired ? progress_.critical_pressure : NAN;
  if (!fluid_) {
    std::fprintf(stderr,
                 "[inject] %s after %lld steps (drained): critical pressure %.4g Pa, slip "
                 "%.3g m; %.1f us/step -> %s\n",
                 fired ? "rupture" : "stopped", static_cast<long long>(timer.steps()), critical,
                 slip, timer.microseconds_per_step(), options_.out.c_str());
    return;
  }
  const auto& ft = fluid_->timings();
  std::fprintf(
      stderr,
      "[inject] %s after %lld steps: critical pressure %.4g Pa, slip %.3g m; %.1f "
      "us/step; fluid: %lld remeshes (%lld by deformation, %lld put off a step; "
      "%lld of %lld analyses ordered by METIS, the rest carried the order; %.1f s in "
      "all, last %.3f s), %lld solves (%.3f s; %s), forces %.3f s -> %s\n",
      fired ? "rupture" : "stopped", static_cast<long long>(timer.steps()), critical, slip,
      timer.microseconds_per_step(), static_cast<long long>(ft.remeshes),
      static_cast<long long>(ft.deformation_remeshes), static_cast<long long>(ft.remesh_retries),
      static_cast<long long>(ft.metis_orderings), static_cast<long long>(ft.analyses),
      ft.remesh_seconds, ft.remesh_total(), static_cast<long long>(ft.fluid_steps), ft.solve,
      pfv::solve_precision_summary(config_.fluid, ft).c_str(), ft.forces, options_.out.c_str());
  if (config_.fluid.remesh_lag > 0)
    std::fprintf(stderr, "[inject] fluid: %s\n",
                 pfv::remesh_lag_summary(config_.fluid, ft).c_str());
}

} // namespace gouge
