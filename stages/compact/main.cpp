// gouge-compact: brings the loose sample to a dense layer between the plates at
// [compact] normal_stress, with the small compaction friction and local damping.
// Equilibrium: |σ_n − σ₀| / σ₀ < stress_tolerance and the unbalanced force ratio
// (mean resultant on free particles / mean contact force) < unbalanced_force_tolerance.
#include "dem/contact_effect.hpp"
#include "dem/observables.hpp"
#include "dem/time_step.hpp"
#include "effects/stage_context.hpp"
#include "effects/stage_loop.hpp"
#include "io/stage_io.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

using namespace gouge;

int main(int argc, char** argv) {
  StageSpec spec{"gouge-compact",
                 "Compact a loose sample to [compact] normal_stress",
                 true,
                 true,
                 true,
                 true,
                 {}};
  return run_stage(argc, argv, spec, [](const StageOptions& o) {
    StageInput in = open_stage(o, {"generate", "compact"}, "compact");
    const SceneConfig& cfg = in.config;
    const CompactParams& cp = cfg.compact;
    Scene& scene = in.scene;
    scene.clock.dt = choose_time_step(scene.particles, cfg.material.contact_modulus,
                                      cfg.time.step_factor, cfg.time.allow_unstable_step, cfg.file);
    const EffectContext context = stage_context(cfg, scene, "compact");
    Simulation sim(scene, build_effects(cp.effects, context, "[compact] effects"));
    const double tan_phi = context.contact_law.tan_friction();
    const double band = cfg.post.porosity_band_exclusion >= 0 ? cfg.post.porosity_band_exclusion
                                                              : 3 * cfg.sample.diameter_max;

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
      const Observables ob = measure(s, tan_phi, band);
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
      const Observables ob = measure(s, tan_phi, band);
      return std::abs(ob.normal_stress - cp.normal_stress) <
                 cp.stress_tolerance * cp.normal_stress &&
             ob.unbalanced_force < cp.unbalanced_force_tolerance;
    };
    auto status = [&](const Scene& s) {
      const Observables ob = measure(s, tan_phi, band);
      char b[160];
      std::snprintf(b, sizeof b, "sigma_n=%.4g Pa  n_gap=%.4f  unbalanced=%.3g", ob.normal_stress,
                    ob.porosity_gap, ob.unbalanced_force);
      return std::string(b);
    };
    const StageLoopSettings ls =
        stage_loop_settings("compact", o, cfg.output, cp.max_steps, 0, cp.check_interval);
    CheckpointInfo info = output_info(in, "compact");

    const auto t0 = std::chrono::steady_clock::now();
    const std::int64_t step0 = scene.clock.step;
    const StageOutcome outcome = run_stage_loop(sim, series, ls, info, {row, done, status, {}});
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::int64_t steps = scene.clock.step - step0;

    const Observables ob = measure(scene, tan_phi, band);
    info.results["normal_stress"] = ob.normal_stress;
    info.results["porosity_gap"] = ob.porosity_gap;
    info.results["porosity_band"] = ob.porosity_band;
    info.results["coordination"] = ob.coordination;
    info.results["unbalanced_force"] = ob.unbalanced_force;
    info.results["converged"] = outcome == StageOutcome::Done ? 1.0 : 0.0;
    info.results["dt"] = scene.clock.dt;
    sim.save_state();
    series.save(scene);
    series.write_csv(sibling_path(o.out, "", ".csv"));
    write_checkpoint(o.out, scene, info);
    std::remove(resume_path(o.out).c_str());
    if (outcome == StageOutcome::MaxSteps)
      std::fprintf(stderr, "gouge-compact: warning: max_steps reached before equilibrium\n");
    if (!o.quiet)
      std::fprintf(stderr,
                   "[compact] %s after %lld steps: sigma_n = %.5g Pa, porosity (gap) = %.4f, "
                   "porosity (central band) = %.4f, coordination = %.3f, unbalanced = %.3g, "
                   "%.1f us/step (%.3g particle-steps/s) -> %s\n",
                   outcome == StageOutcome::Done ? "equilibrium" : "stopped",
                   static_cast<long long>(steps), ob.normal_stress, ob.porosity_gap,
                   ob.porosity_band, ob.coordination, ob.unbalanced_force,
                   steps ? 1e6 * wall / steps : 0.0,
                   wall > 0 ? steps * double(scene.particles.size()) / wall : 0.0, o.out.c_str());
  });
}
