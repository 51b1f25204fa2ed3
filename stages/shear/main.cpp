// gouge-shear: drained shear of the compacted layer to steady state. The particles
// touching a plate when shear starts are glued to it; the top plate moves along x at
// [shear] velocity while the vertical servo holds [compact] normal_stress. Stops at
// steady state (dem/steady_state.hpp, on the time series) or at max_strain.
#include "core/restart_state.hpp"
#include "dem/plate_glue.hpp"
#include "dem/plate_stress_mean.hpp"
#include "dem/steady_state.hpp"
#include "effects/stage_context.hpp"
#include "effects/stage_loop.hpp"
#include "effects/stage_start.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace gouge;

int main(int argc, char** argv) {
  const StageSpec spec{.program = "gouge-shear",
                       .description = "Drained shear of a compacted layer to steady state",
                       .has_resume = true};
  return run_stage(argc, argv, spec, [](const StageOptions& o) {
    StageStart start = start_stage(o, {"compact", "shear"}, "shear");
    const SceneConfig& cfg = start.in.config;
    const ShearParams& sp = cfg.shear;
    Scene& scene = start.in.scene;
    // Where shear started (slip and thickness), kept for resumed and continued runs.
    if (!missing_state_keys(scene, "shear", {"start_slip", "start_gap"}).empty()) {
      const auto glued = glue_to_plates(scene, sp.glue_distance);
      if (!o.quiet)
        std::fprintf(stderr, "[shear] glued %lld particles to the bottom plate, %lld to the top\n",
                     static_cast<long long>(glued[kBottom]), static_cast<long long>(glued[kTop]));
      state_value(scene, "shear", "start_slip") = scene.plates[kTop].position.x();
      state_value(scene, "shear", "start_gap") = scene.gap();
    }
    const double slip0 = state_value(scene, "shear", "start_slip");
    const double gap0 = state_value(scene, "shear", "start_gap");
    Simulation sim(
        scene, build_effects(sp.effects, stage_context(cfg, scene, "shear"), "[shear] effects"));

    // shear_stress, normal_stress and friction are means over the steps since the last row.
    TimeSeries series({{"step", "1"},
                       {"time", "s"},
                       {"shear_strain", "1"},
                       {"shear_stress", "Pa"},
                       {"normal_stress", "Pa"},
                       {"friction", "1"},
                       {"porosity_gap", "1"},
                       {"porosity_free_particles", "1"},
                       {"porosity_band", "1"},
                       {"thickness", "m"},
                       {"top_plate_x", "m"},
                       {"top_plate_y", "m"},
                       {"top_plate_velocity_x", "m/s"},
                       {"top_plate_velocity_y", "m/s"},
                       {"contacts", "1"},
                       {"sliding_contacts", "1"},
                       {"kinetic_energy", "J"},
                       {"unbalanced_force", "1"}});
    if (o.resume) series.restore(scene);
    auto strain_of = [&](const Scene& s) { return (s.plates[kTop].position.x() - slip0) / gap0; };
    PlateStressMean plate_means(scene);
    auto row = [&](const Scene& s) {
      const Observables ob = start.measure(s);
      const auto [sigma, tau] = plate_means.take(s);
      return std::vector<double>{double(s.clock.step),
                                 s.clock.time,
                                 strain_of(s),
                                 tau,
                                 sigma,
                                 sigma > 0 ? tau / sigma : 0,
                                 ob.porosity_gap,
                                 ob.porosity_free_particles,
                                 ob.porosity_band,
                                 ob.gap,
                                 s.plates[kTop].position.x(),
                                 s.plates[kTop].position.y(),
                                 s.plates[kTop].velocity.x(),
                                 s.plates[kTop].velocity.y(),
                                 double(ob.contacts + ob.plate_contacts),
                                 double(ob.sliding),
                                 ob.kinetic_energy,
                                 ob.unbalanced_force};
    };
    const SteadyStateParams ssp{sp.min_strain,
                                sp.steady_window,
                                sp.steady_trend_tolerance,
                                sp.steady_porosity_trend_tolerance,
                                sp.steady_band,
                                10,
                                sp.stop_band};
    SteadyStateResult steady;
    auto column = [&](const char* name) {
      std::vector<double> v(series.rows());
      for (std::size_t r = 0; r < v.size(); ++r)
        v[r] = series.at(r, name);
      return v;
    };
    std::size_t tested_rows = 0;
    SteadyStop stop(ssp);
    auto done = [&](const Scene& s) {
      if (strain_of(s) >= sp.max_strain) return true;
      if (series.rows() == tested_rows) return false;
      tested_rows = series.rows();
      return stop.update(column("shear_strain"), column("friction"), column("porosity_gap"),
                         column("shear_stress"));
    };
    auto status = [&](const Scene& s) {
      const Observables ob = start.measure(s);
      char b[200];
      std::snprintf(b, sizeof b, "strain=%.4f mu=%.4f n=%.4f sigma_n=%.4g Pa", strain_of(s),
                    ob.normal_stress > 0 ? ob.shear_stress / ob.normal_stress : 0, ob.porosity_gap,
                    ob.normal_stress);
      return std::string(b);
    };

    StageTimer timer(scene);
    auto each_step = [&](Scene& s) { plate_means.accumulate(s); };
    const StageOutcome outcome = run_stage_loop(
        sim, series, stage_loop_settings("shear", o, cfg.output, sp.max_steps, sp.checkpoint_every),
        start.info, {row, done, status, each_step});
    timer.stop(scene);
    // The rows a guard's early return left unread; true when the last row is the stop.
    const bool at_stop = stop.update(column("shear_strain"), column("friction"),
                                     column("porosity_gap"), column("shear_stress"));
    // Window means; if the run stopped on a guard, the last window's means, flagged.
    SteadyStateParams window_params = ssp;
    steady = test_steady_state(column("shear_strain"), column("friction"), column("porosity_gap"),
                               column("shear_stress"), window_params);
    if (steady.samples == 0) {
      window_params.min_strain = 0;
      window_params.min_samples = 1;
      window_params.window = std::min(ssp.window, std::max(strain_of(scene), 1e-12));
      steady = test_steady_state(column("shear_strain"), column("friction"), column("porosity_gap"),
                                 column("shear_stress"), window_params);
    }
    const Observables ob = start.measure(scene);
    CheckpointInfo info = start.info;
    info.results["tau_ss"] = steady.shear_stress_mean;
    info.results["mu_ss"] = steady.friction_mean;
    info.results["porosity_ss"] = steady.porosity_mean;
    info.results["mu_ss_std"] = steady.friction_std;
    // Steady: the detector found the steady state (the window at the stop, later than the
    // first steady row, need not pass the trend test again); a run a guard stopped before
    // that row is not.
    const bool steady_state = stop.steady_found();
    info.results["steady"] = steady_state ? 1.0 : 0.0;
    if (stop.steady_found()) info.results["steady_first_strain"] = stop.first_steady_strain();
    info.results["stop_friction_deviation"] = steady.last_friction_deviation;
    info.labels["stop_friction_deviation_definition"] =
        "(mu of the last row - mu_ss) / mu_ss_std over the window";
    info.results["shear_strain"] = strain_of(scene);
    info.results["normal_stress"] = ob.normal_stress;
    info.labels["porosity_ss_definition"] = "1 - V_solid / (gap * Lx * Lz), window mean";
    // The paper group's definition, over the same window: only the particles not glued to
    // a plate count as solid (docs/validation.md, porosity).
    info.results["porosity_free_particles_ss"] =
        test_steady_state(column("shear_strain"), column("friction"),
                          column("porosity_free_particles"), column("shear_stress"), window_params)
            .porosity_mean;
    info.labels["porosity_free_particles_ss_definition"] =
        "1 - V_free / (gap * Lx * Lz), free = not glued to a plate, window mean";
    finish_stage(o, sim, series, info);
    const char* guard = outcome == StageOutcome::MaxSteps ? "max_steps" : "max_strain";
    if (stop.band_missed())
      std::fprintf(stderr,
                   "gouge-shear: warning: no row within [shear] stop_band = %g window standard "
                   "deviations of the mean in the window of strain after the steady state "
                   "(strain %.4f): stopped a window later\n",
                   sp.stop_band, stop.first_steady_strain());
    else if (!steady_state)
      std::fprintf(stderr, "gouge-shear: warning: stopped by %s before a steady state\n", guard);
    else if (!at_stop)
      std::fprintf(stderr,
                   "gouge-shear: warning: stopped by %s %.4f of strain after the steady state, "
                   "before a row within [shear] stop_band = %g\n",
                   guard, strain_of(scene) - stop.first_steady_strain(), sp.stop_band);
    if (!o.quiet && stop.steady_found())
      std::fprintf(stderr,
                   "[shear] steady from strain %.4f; stopped on a row %+.2f window standard "
                   "deviations from the mean ([shear] stop_band %g)\n",
                   stop.first_steady_strain(), steady.last_friction_deviation, sp.stop_band);
    if (!o.quiet)
      std::fprintf(stderr,
                   "[shear] %s at strain %.4f after %lld steps: mu_ss = %.4f (std %.4f), "
                   "tau_ss = %.5g Pa, porosity_ss (gap) = %.4f, %.1f us/step "
                   "(%.3g particle-steps/s) -> %s\n",
                   steady_state ? "steady state" : "stopped", strain_of(scene),
                   static_cast<long long>(timer.steps()), steady.friction_mean, steady.friction_std,
                   steady.shear_stress_mean, steady.porosity_mean, timer.microseconds_per_step(),
                   timer.particle_steps_per_second(scene), o.out.c_str());
  });
}
