// gouge-inject: the pore-pressure-step creep test of the paper. From the sheared steady
// state, the shear stress is held at shear_stress_ratio × tau_ss (servo on the top
// plate's x velocity), σ_n at [compact] normal_stress (servo on contacts + fluid).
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
#include "core/errors.hpp"
#include "dem/analysis_slip_onset.hpp"
#include "dem/contact_effect.hpp"
#include "dem/observables.hpp"
#include "dem/plate_control.hpp"
#include "dem/plate_stress_mean.hpp"
#include "dem/shear_relaxation.hpp"
#include "dem/time_step.hpp"
#include "effects/stage_context.hpp"
#include "effects/stage_loop.hpp"
#include "io/stage_io.hpp"
#include "pfv/pfv_effect.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

using namespace gouge;

namespace {

/// Progress of the test kept in the scene state, so a resumed run continues it exactly.
struct InjectState {
  static constexpr std::size_t kSize = 14;
  std::vector<double>& v;
  explicit InjectState(Scene& s) : v(s.state["inject"]["progress"].real) {
    if (v.size() != kSize) v.assign(kSize, 0.0);
  }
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

std::vector<std::string> without(const std::vector<std::string>& names,
                                 std::initializer_list<std::string_view> left_out) {
  std::vector<std::string> kept;
  for (const auto& n : names)
    if (std::find(left_out.begin(), left_out.end(), n) == left_out.end()) kept.push_back(n);
  return kept;
}

/// The relaxation's effects: the stage's without the fluid (no pressure yet, and the
/// group's protocol relaxes dry), with Cundall damping at relax_damping.
std::vector<std::string> relaxation_effects(const InjectParams& ip) {
  std::vector<std::string> names = without(ip.effects, {"pfv", "damping"});
  if (ip.relax_damping > 0) names.push_back("damping");
  return names;
}

/// The onset of fast slip read from the whole series (a resumed run has it all): the
/// pressure at fixed slip velocities, and where the velocity leaves the creep by a factor
/// kOnsetFactor (dem/analysis_slip_onset.hpp). Attributes are left out when not reached.
void record_slip_onset(const TimeSeries& series, CheckpointInfo& info) {
  constexpr double kOnsetFactor = 10;
  InjectionRows rows;
  // The pressure phase's rows, from the relaxation's last row (the pressure start) on.
  std::size_t first = 0;
  for (std::size_t r = 0; r < series.rows(); ++r)
    if (series.at(r, "relaxing") != 0) first = r;
  for (std::size_t r = first; r < series.rows(); ++r) {
    rows.time.push_back(series.at(r, "time"));
    rows.imposed_pressure.push_back(series.at(r, "imposed_pressure"));
    rows.mean_pore_pressure.push_back(series.at(r, "mean_pore_pressure"));
    rows.slip_velocity.push_back(series.at(r, "slip_velocity"));
  }
  if (rows.time.empty()) return;
  for (const auto& [name, v] : {std::pair{"critical_pressure_at_v0.05", 0.05},
                                {"critical_pressure_at_v0.1", 0.1},
                                {"critical_pressure_at_v0.2", 0.2}}) {
    const SlipOnset t = slip_at_threshold(rows, v);
    if (t.found) info.results[name] = t.imposed_pressure;
  }
  const SlipOnset o = slip_onset(rows, kOnsetFactor);
  info.labels["onset_definition"] =
      "slip velocity above " + std::to_string(int(kOnsetFactor)) +
      " x the creep velocity (median of the completed levels' mean slip velocities), log v "
      "interpolated between rows; pressures at that time";
  if (!o.found) return;
  info.results["onset_pore_pressure"] = o.mean_pore_pressure;
  info.results["onset_imposed_pressure"] = o.imposed_pressure;
  info.results["onset_time"] = o.time - rows.time.front();
  info.results["onset_creep_velocity"] = o.creep_velocity;
}

} // namespace

int main(int argc, char** argv) {
  StageSpec spec{"gouge-inject",
                 "Pore-pressure-step creep test on a sheared layer (DEM-PFV)",
                 true,
                 true,
                 true,
                 true,
                 {}};
  return run_stage(argc, argv, spec, [](const StageOptions& o) {
    StageInput in = open_stage(o, {"shear"}, "inject");
    const SceneConfig& cfg = in.config;
    const InjectParams& ip = cfg.inject;
    Scene& scene = in.scene;
    const std::string tau_key = o.resume ? "tau_ss_input" : "tau_ss";
    if (!in.input_info.results.contains(tau_key))
      throw UserError((o.resume ? resume_path(o.out) : o.in) + ": root attribute " + tau_key +
                      " is missing (not a steady-state shear checkpoint?)");
    const double tau_ss = in.input_info.results.at(tau_key);
    // The test holds a fraction of the steady shear stress: it must be one.
    if (!(tau_ss > 0) || !std::isfinite(tau_ss))
      throw UserError((o.resume ? resume_path(o.out) : o.in) + ": attribute " + tau_key + " is " +
                      std::to_string(tau_ss) +
                      ", must be finite and > 0 (the shear stress the test holds)");
    scene.clock.dt = choose_time_step(scene.particles, cfg.material.contact_modulus,
                                      cfg.time.step_factor, cfg.time.allow_unstable_step, cfg.file);
    if (o.resume) {
      const auto& progress = scene.state["inject"]["progress"].real;
      if (progress.size() != InjectState::kSize)
        throw UserError(resume_path(o.out) + ": state inject/progress has " +
                        std::to_string(progress.size()) + " values, not " +
                        std::to_string(InjectState::kSize) +
                        " (written by another version of gouge-inject); run without --resume");
    }
    InjectState st(scene);
    // The pressure phase begins here: rotations are accumulated from the injection start
    // (SI §2.2), the pressure levels and the trigger count from this step.
    auto begin_pressure_phase = [&] {
      for (auto& r : scene.particles.rotation)
        r.setZero();
      st.relaxed() = 1;
      st.start_step() = double(scene.clock.step);
      st.pressure_start_slip() = scene.plates[kTop].position.x();
      st.pressure_start_time() = scene.clock.time;
    };
    if (!o.resume) {
      scene.state.erase("fluid");
      st.v.assign(InjectState::kSize, 0.0);
      st.relax_start_step() = double(scene.clock.step);
      st.start_slip() = scene.plates[kTop].position.x();
      st.row_slip() = st.start_slip();
      st.row_time() = scene.clock.time;
      if (ip.relax_max_steps == 0) begin_pressure_phase();
    }
    // Set when the pressure phase begins (the fluid's mesh is made from its first state).
    std::int64_t start = static_cast<std::int64_t>(st.start_step());
    std::optional<Simulation> sim;
    pfv::PfvEffect* fluid = nullptr;
    // The drained limit: no fluid; the pore pressure is the imposed one everywhere, so the
    // contacts carry sigma_n - P (a uniform pressure puts no net force on a grain).
    const bool drained = ip.fluid_model == "drained";
    NormalStressServo* normal_servo = nullptr;
    const EffectContext context = stage_context(cfg, scene, "inject", tau_ss);
    const double tan_phi = context.contact_law.tan_friction();
    const double band = cfg.post.porosity_band_exclusion >= 0 ? cfg.post.porosity_band_exclusion
                                                              : 3 * cfg.sample.diameter_max;
    // No pressure before the pressure phase (the relaxation's rows report 0).
    auto level_pressure = [&](std::int64_t k) {
      return st.relaxed() == 0 ? 0.0 : double(k / ip.steps_per_pressure_step) * ip.pressure_step;
    };
    // The pressure the next step will impose (set after each step for the next one) ...
    auto imposed = [&](const Scene& s) { return level_pressure(s.clock.step - start); };
    // ... and the one the last step imposed: the state at step k (its row, its slip
    // velocity, a trigger that fires on it) was computed under this one. They differ on
    // the first step of a new level, where the state has not yet felt the new pressure.
    auto applied = [&](const Scene& s) {
      return level_pressure(std::max<std::int64_t>(s.clock.step - start - 1, 0));
    };
    CheckpointInfo info = output_info(in, "inject");
    info.results["tau_ss_input"] = tau_ss;
    info.results["shear_stress_target"] = ip.shear_stress_ratio * tau_ss;
    TimeSeries series({{"step", "1"},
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
                       {"fluid_solve_time", "s", true}});
    if (o.resume) series.restore(scene);
    // Snapshots are pending until the run completes (stage_io.hpp): a killed or failed run
    // leaves the last finished run's set as it was.
    auto snapshot = [&](const std::string& tag) {
      const std::string path = sibling_path(o.out, "-" + tag, ".h5");
      CheckpointInfo i = info;
      i.labels["snapshot"] = tag;
      i.results["imposed_pressure"] = applied(scene);
      sim->save_state();
      series.save(scene); // the injection's rows so far, resumed or not
      write_checkpoint(pending_path(path), scene, i);
      st.snapshots() += 1;
    };
    // Effective normal stress on the top plate: total minus the fluid's share (on the
    // plate face and on the glued particles).
    auto fluid_normal_stress = [&](const Scene& s) {
      if (!fluid) return 0.0; // the relaxation is dry
      double f = fluid->plate_forces()[kTop].y();
      const auto pf = fluid->particle_forces();
      for (std::size_t p = 0; p < s.particles.size(); ++p)
        if (s.particles.group[p] == static_cast<int>(Group::TopPlate) && p < pf.size())
          f += pf[p].y();
      return f / s.cell.area();
    };
    // The pore pressures: the fluid's, the imposed one (drained), none (relaxing).
    auto pore_pressures = [&](const Scene& s) {
      pfv::PressureStats ps{};
      if (fluid) return fluid->pressure_stats();
      if (drained && st.relaxed() != 0) ps.mean = ps.max = ps.min = applied(s);
      return ps;
    };
    PlateStressMean plate_means(scene);
    double last_velocity = 0;
    auto row = [&](const Scene& s) {
      const Observables ob = measure(s, tan_phi, band);
      const auto [sigma, tau] = plate_means.take(s);
      // Drained: the plate's force is the contacts' alone, sigma_n - P.
      const double effective = drained ? sigma : sigma - fluid_normal_stress(s);
      const double total = drained ? sigma + applied(s) : sigma;
      const double slip = s.plates[kTop].position.x() - st.start_slip();
      const double dt_row = s.clock.time - st.row_time();
      last_velocity = dt_row > 0 ? (s.plates[kTop].position.x() - st.row_slip()) / dt_row
                                 : s.plates[kTop].velocity.x();
      st.row_slip() = s.plates[kTop].position.x();
      st.row_time() = s.clock.time;
      const auto ps = pore_pressures(s);
      return std::vector<double>{double(s.clock.step),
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
                                 last_velocity,
                                 ob.porosity_gap,
                                 ob.porosity_free_particles,
                                 ob.gap,
                                 double(ob.contacts + ob.plate_contacts),
                                 double(ob.sliding),
                                 ob.kinetic_energy,
                                 st.relaxed() == 0 ? 1.0 : 0.0,
                                 fluid ? fluid->timings().solve : 0.0};
    };
    const StageLoopSettings ls =
        stage_loop_settings("inject", o, cfg.output, ip.max_steps, ip.checkpoint_every);
    const auto t0 = std::chrono::steady_clock::now();
    const std::int64_t step0 = scene.clock.step;

    if (st.relaxed() == 0) {
      // Dry and damped, the shear servo capped: τ settles at the target with the plate at
      // rest before any pressure is imposed (dem/shear_relaxation.hpp).
      SceneConfig relax_cfg = cfg;
      relax_cfg.shear_stress_servo.max_velocity =
          std::min(cfg.shear_stress_servo.max_velocity, ip.relax_max_velocity);
      EffectContext relax_context = stage_context(relax_cfg, scene, "inject", tau_ss);
      relax_context.damping.coefficient = ip.relax_damping;
      Simulation relax(scene,
                       build_effects(relaxation_effects(ip), relax_context, "[inject] effects"));
      const double target = ip.shear_stress_ratio * tau_ss;
      ShearRelaxation settling(scene, {target, ip.relax_tolerance, ip.relax_plate_velocity});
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
        plate_means.accumulate(s);
        settling.accumulate(s);
      };
      const StageLoopSettings rls =
          stage_loop_settings("inject-relaxation", o, cfg.output, ip.relax_max_steps,
                              ip.checkpoint_every, ip.relax_check_interval);
      const StageOutcome r =
          run_stage_loop(relax, series, rls, info, {row, settled, relax_status, relax_step});
      if (series.at(series.rows() - 1, "step") != double(scene.clock.step))
        series.add_row(row(scene)); // the relaxation's last row: the pressure start
      relax.save_state(); // the servos' integrals, which the pressure phase's servos take up
      st.relax_settled() = r == StageOutcome::Done ? 1 : 0;
      if (r != StageOutcome::Done)
        std::fprintf(stderr,
                     "gouge-inject: warning: the relaxation did not settle within "
                     "[inject] relax_max_steps = %lld (last interval: <tau>/target - 1 = %.2e, "
                     "<v_x> = %.2e m/s); the pressure steps start anyway\n",
                     static_cast<long long>(ip.relax_max_steps), last.relative_error,
                     last.mean_plate_velocity);
      begin_pressure_phase();
    }
    start = static_cast<std::int64_t>(st.start_step());
    sim.emplace(scene, build_effects(drained ? without(ip.effects, {"pfv"}) : ip.effects, context,
                                     "[inject] effects"));
    fluid = sim->find<pfv::PfvEffect>();
    normal_servo = sim->find<NormalStressServo>();
    if (drained && !normal_servo)
      throw UserError(cfg.file + ": [inject] fluid_model = \"drained\" holds sigma_n - P with the "
                                 "normal servo: effects must list \"plate_servo\"");
    // The pressure the next step imposes: on the bottom plate's cells, or (drained) as the
    // normal servo's target sigma_n - P.
    auto impose = [&](const Scene& s) {
      if (fluid) fluid->set_plate_pressure(kBottom, imposed(s));
      if (drained) normal_servo->set_target(cfg.compact.normal_stress - imposed(s));
    };
    impose(scene);
    if (fluid) fluid->set_no_flux(kTop);
    if (st.started() == 0) {
      discard_pending_snapshots(o.out);
      snapshot("start");
      st.started() = 1;
    }

    std::size_t next_snapshot = 0;
    std::vector<double> snap_p = ip.snapshot_pressures;
    std::sort(snap_p.begin(), snap_p.end());
    // Skip the creep snapshots a resumed run already wrote (the start one is first).
    next_snapshot =
        std::min<std::size_t>(snap_p.size(), std::size_t(std::max(0.0, st.snapshots() - 1)));
    auto each_step = [&](Scene& s) {
      plate_means.accumulate(s);
      const std::int64_t k = s.clock.step - start;
      // The last step of a pressure level holding a snapshot pressure: the creep state.
      if (next_snapshot < snap_p.size() && k % ip.steps_per_pressure_step == 0 && k > 0 &&
          level_pressure(k - 1) >= snap_p[next_snapshot]) {
        char tag[64];
        std::snprintf(tag, sizeof tag, "creep-%.0fkPa", level_pressure(k - 1) / 1e3);
        snapshot(tag);
        while (next_snapshot < snap_p.size() && snap_p[next_snapshot] <= level_pressure(k - 1))
          ++next_snapshot;
      }
      impose(s);
    };
    auto done = [&](const Scene& s) {
      const double p = applied(s);
      // Armed once the first pressure level is over (the start of the test, where the plate
      // leaves its shear velocity for the servo's, is not a rupture).
      const bool armed = s.clock.step - start >= ip.steps_per_pressure_step;
      if (st.fired() == 0 && armed && last_velocity > ip.rupture_slip_velocity) {
        st.fired() = 1;
        st.critical_pressure() = p;
        st.trigger_slip() = s.plates[kTop].position.x();
        snapshot("rupture");
        if (!o.quiet)
          std::fprintf(stderr,
                       "[inject] rupture trigger at step %lld: imposed P = %.4g Pa, slip "
                       "velocity %.3g m/s\n",
                       static_cast<long long>(s.clock.step), p, last_velocity);
      }
      if (st.fired() != 0)
        return s.plates[kTop].position.x() - st.trigger_slip() >= ip.slip_after_rupture;
      return imposed(s) > ip.max_pressure; // the next level would pass it
    };
    auto status = [&](const Scene& s) {
      const auto ps = pore_pressures(s);
      char b[200];
      std::snprintf(b, sizeof b, "P=%.4g Pa  mean p=%.4g Pa  slip=%.3g m  v=%.3g m/s", applied(s),
                    ps.mean, s.plates[kTop].position.x() - st.start_slip(),
                    s.plates[kTop].velocity.x());
      return std::string(b);
    };
    const StageOutcome outcome =
        run_stage_loop(*sim, series, ls, info, {row, done, status, each_step});
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::int64_t steps = scene.clock.step - step0;

    if (st.fired() != 0) info.results["critical_pressure"] = st.critical_pressure();
    record_slip_onset(series, info);
    info.results["final_imposed_pressure"] = applied(scene);
    info.results["slip"] = scene.plates[kTop].position.x() - st.start_slip();
    info.results["relaxation_steps"] = st.start_step() - st.relax_start_step();
    info.results["relaxation_settled"] = st.relax_settled();
    info.results["relaxation_slip"] = st.pressure_start_slip() - st.start_slip();
    info.results["pressure_start_time"] = st.pressure_start_time();
    info.results["dt"] = scene.clock.dt;
    std::string files;
    for (const auto& f : pending_snapshots(o.out))
      files += (files.empty() ? "" : ";") + f;
    info.labels["snapshots_this_run"] = files;
    sim->save_state();
    series.save(scene);
    series.write_csv(sibling_path(o.out, "", ".csv"));
    write_checkpoint(o.out, scene, info);
    publish_snapshots(o.out, {"-start.h5", "-creep-*.h5", "-rupture.h5"});
    std::remove(resume_path(o.out).c_str());
    if (st.fired() == 0)
      std::fprintf(stderr, "gouge-inject: warning: no rupture before %s (imposed P = %.4g Pa)\n",
                   outcome == StageOutcome::MaxSteps ? "max_steps" : "max_pressure",
                   applied(scene));
    if (!o.quiet && !fluid)
      std::fprintf(stderr,
                   "[inject] %s after %lld steps (drained): critical pressure %.4g Pa, slip "
                   "%.3g m; %.1f us/step -> %s\n",
                   st.fired() != 0 ? "rupture" : "stopped", static_cast<long long>(steps),
                   st.fired() != 0 ? st.critical_pressure() : NAN,
                   scene.plates[kTop].position.x() - st.start_slip(),
                   steps ? 1e6 * wall / steps : 0.0, o.out.c_str());
    if (!fluid) return;
    const auto& ft = fluid->timings();
    if (!o.quiet)
      std::fprintf(
          stderr,
          "[inject] %s after %lld steps: critical pressure %.4g Pa, slip %.3g m; %.1f "
          "us/step; fluid: %lld remeshes (%lld by deformation, %lld put off a step; "
          "%lld of %lld analyses ordered by METIS, the rest carried the order; %.1f s in "
          "all, last %.3f s), %lld solves "
          "(%.3f s; %s), forces "
          "%.3f s -> %s\n",
          st.fired() != 0 ? "rupture" : "stopped", static_cast<long long>(steps),
          st.fired() != 0 ? st.critical_pressure() : NAN,
          scene.plates[kTop].position.x() - st.start_slip(), steps ? 1e6 * wall / steps : 0.0,
          static_cast<long long>(ft.remeshes), static_cast<long long>(ft.deformation_remeshes),
          static_cast<long long>(ft.remesh_retries), static_cast<long long>(ft.metis_orderings),
          static_cast<long long>(ft.analyses), ft.remesh_seconds, ft.remesh_total(),
          static_cast<long long>(ft.fluid_steps), ft.solve,
          pfv::solve_precision_summary(cfg.fluid, ft).c_str(), ft.forces, o.out.c_str());
    if (!o.quiet && cfg.fluid.remesh_lag > 0)
      std::fprintf(stderr, "[inject] fluid: %s\n", pfv::remesh_lag_summary(cfg.fluid, ft).c_str());
  });
}
