// gouge-compact: brings the loose sample to a dense layer between the plates at
// [compact] normal_stress, with the small compaction friction and local damping.
// Equilibrium: |σ_n − σ₀| / σ₀ < stress_tolerance and the unbalanced force ratio
// (mean resultant on free particles / mean contact force) < unbalanced_force_tolerance.
#include "effects/stage_context.hpp"
#include "effects/stage_loop.hpp"
#include "effects/stage_start.hpp"

#include <cmath>
#include <cstdio>

using namespace gouge;

int main(int argc, char** argv) {
  const StageSpec spec{.program = "gouge-compact",
                       .description = "Compact a loose sample to [compact] normal_stress",
                       .has_resume = true};
  return run_stage(argc, argv, spec, [](const StageOptions& o) {
    StageStart start = start_stage(o, {"generate", "compact"}, "compact");
    const SceneConfig& cfg = start.in.config;
    const CompactParams& cp = cfg.compact;
    Scene& scene = start.in.scene;
    Simulation sim(scene, build_effects(cp.effects, stage_context(cfg, scene, "compact"),
                                        "[compact] effects"));

    TimeSeries series({{"step", "1"},
                       {"time", "s"},
                       {"normal_stress", "Pa"},
                       {"gap", "m"},
                       {"porosity_gap", "1"},
                       {"porosity_band", "1"},
                       {"coordination", "1"},
                       {"contacts", "1"},
                       {"kinetic_energy", "J"},
                       {"unbalanced_force", "1"},
                       {"top_plate_velocity_y", "m/s"}});
    if (o.resume) series.restore(scene);
    auto row = [&](const Scene& s) {
      const Observables ob = start.measure(s);
      return std::vector<double>{double(s.clock.step),
                                 s.clock.time,
                                 ob.normal_stress,
                                 ob.gap,
                                 ob.porosity_gap,
                                 ob.porosity_band,
                                 ob.coordination,
                                 double(ob.contacts),
                                 ob.kinetic_energy,
                                 ob.unbalanced_force,
                                 s.plates[kTop].velocity.y()};
    };
    auto done = [&](const Scene& s) {
      const Observables ob = start.measure(s);
      return std::abs(ob.normal_stress - cp.normal_stress) <
                 cp.stress_tolerance * cp.normal_stress &&
             ob.unbalanced_force < cp.unbalanced_force_tolerance;
    };
    auto status = [&](const Scene& s) {
      const Observables ob = start.measure(s);
      char b[160];
      std::snprintf(b, sizeof b, "sigma_n=%.4g Pa  n_gap=%.4f  unbalanced=%.3g", ob.normal_stress,
                    ob.porosity_gap, ob.unbalanced_force);
      return std::string(b);
    };

    StageTimer timer(scene);
    const StageOutcome outcome = run_stage_loop(
        sim, series,
        stage_loop_settings("compact", o, cfg.output, cp.max_steps, 0, cp.check_interval),
        start.info, {row, done, status, {}});
    timer.stop(scene);

    CheckpointInfo info = start.info;
    const Observables ob = start.measure(scene);
    info.results["normal_stress"] = ob.normal_stress;
    info.results["porosity_gap"] = ob.porosity_gap;
    info.results["porosity_band"] = ob.porosity_band;
    info.results["coordination"] = ob.coordination;
    info.results["unbalanced_force"] = ob.unbalanced_force;
    info.results["converged"] = outcome == StageOutcome::Done ? 1.0 : 0.0;
    finish_stage(o, sim, series, info);
    if (outcome == StageOutcome::MaxSteps)
      std::fprintf(stderr, "gouge-compact: warning: max_steps reached before equilibrium\n");
    if (!o.quiet)
      std::fprintf(stderr,
                   "[compact] %s after %lld steps: sigma_n = %.5g Pa, porosity (gap) = %.4f, "
                   "porosity (central band) = %.4f, coordination = %.3f, unbalanced = %.3g, "
                   "%.1f us/step (%.3g particle-steps/s) -> %s\n",
                   outcome == StageOutcome::Done ? "equilibrium" : "stopped",
                   static_cast<long long>(timer.steps()), ob.normal_stress, ob.porosity_gap,
                   ob.porosity_band, ob.coordination, ob.unbalanced_force,
                   timer.microseconds_per_step(), timer.particle_steps_per_second(scene),
                   o.out.c_str());
  });
}
