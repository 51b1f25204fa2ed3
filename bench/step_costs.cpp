// bench-step_costs CHECKPOINT.h5 [CONFIG.toml] [STEPS] [THREADS]
// The cost of a dry step and of a coupled (DEM-PFV) step on the same state, effect by
// effect. From a shear (or compact) checkpoint it builds the shear stage's effects
// exactly as gouge-shear does and times STEPS steps, then the inject stage's effects as
// gouge-inject does (pore pressure 1e5 Pa on the bottom plate, no flux at the top) and
// times STEPS coupled steps after the first fluid step. Prints ms/step per effect and
// the pfv effect's parts (volume update, solve, forces, remesh amortized over
// [fluid] remesh_interval), the coupled/dry ratio, and the peak resident memory.
#include "bench_scene.hpp"
#include "config/scene_config.hpp"
#include "core/errors.hpp"
#include "core/parallel.hpp"
#include "dem/contact_effect.hpp"
#include "effects/simulation.hpp"
#include "effects/stage_context.hpp"
#include "io/checkpoint.hpp"
#include "pfv/pfv_effect.hpp"

#include <chrono>
#include <cstdio>
#include <omp.h>
#include <sys/resource.h>

using namespace gouge;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0; // Linux: kB
}

/// Times `steps` steps and prints one line per effect; returns the wall time per step.
double time_steps(Simulation& sim, int steps, const char* label) {
  sim.reset_costs();
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < steps; ++k)
    sim.step();
  const double per_step = seconds_since(t0) / steps;
  std::printf("%s step: %.3f ms/step (%d steps)\n", label, 1e3 * per_step, steps);
  for (const auto& c : sim.costs())
    std::printf("  %-20s %8.3f ms/step  %5.1f%%\n", c.name.c_str(), 1e3 * c.seconds / steps,
                100 * c.seconds / steps / per_step);
  return per_step;
}

} // namespace

int main(int argc, char** argv) {
  gouge::limit_blas_threads(); // as every stage does: the shell's setting changes no figure
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s CHECKPOINT.h5 [CONFIG.toml] [STEPS] [THREADS]\n", argv[0]);
    return 1;
  }
  try {
    const int steps = argc > 3 ? std::atoi(argv[3]) : 200;
    const int threads = argc > 4 ? std::atoi(argv[4]) : 1;
    omp_set_num_threads(threads);
    testing::BenchScene input = testing::load_bench_scene(argv[1], argc > 2 ? argv[2] : "");
    const SceneConfig& cfg = input.config;
    const CheckpointInfo& info = input.info;
    const Scene& base = input.scene;
    const std::string& config = cfg.file;
    const double tau_ss = info.results.contains("tau_ss")
                              ? info.results.at("tau_ss")
                              : -base.plates[kTop].force.x() / base.cell.area();
    std::printf("bench-step_costs: %zu particles from %s (stage %s), dt = %.3e s, %d threads\n"
                "  %s\n",
                base.particles.size(), argv[1], info.stage.c_str(), base.clock.dt, threads,
                testing::thread_environment().c_str());

    double dry = 0;
    {
      Scene scene = base;
      Simulation sim(scene, build_effects(cfg.shear.effects, stage_context(cfg, scene, "shear"),
                                          "[shear] effects"));
      for (int k = 0; k < 100; ++k)
        sim.step(); // warm-up: neighbour list built, caches filled
      dry = time_steps(sim, steps, "dry (shear effects)");
    }
    {
      Scene scene = base;
      scene.state.erase("fluid");
      const auto t0 = std::chrono::steady_clock::now();
      Simulation sim(scene,
                     build_effects(cfg.inject.effects, stage_context(cfg, scene, "inject", tau_ss),
                                   "[inject] effects"));
      auto* fluid = sim.find<pfv::PfvEffect>();
      if (!fluid) throw UserError(config + ": [inject] effects: no 'pfv' to time");
      fluid->set_plate_pressure(kBottom, 1e5);
      fluid->set_no_flux(kTop);
      // The first step records the volumes; the first fluid solve (which assembles and
      // factorizes) comes solve_interval steps later: both stay out of the timed steps.
      sim.step();
      while (fluid->timings().fluid_steps < 1)
        sim.step();
      const double setup = seconds_since(t0);
      const pfv::PfvTimings before = fluid->timings();
      const double coupled = time_steps(sim, steps, "coupled (inject effects)");
      const pfv::PfvTimings after = fluid->timings();
      const double meshes = double(std::max<std::int64_t>(before.remeshes, 1));
      const double remesh = before.remesh_total() / meshes;
      const double fluid_steps = double(after.fluid_steps - before.fluid_steps);
      std::printf(
          "  pfv parts: volume update %.3f, solve %.3f, forces %.3f ms/step; "
          "%.0f fluid solves and %lld remeshes (%lld by deformation) in %d steps\n",
          1e3 * (after.volume_update - before.volume_update) / steps,
          1e3 * (after.solve - before.solve) / steps, 1e3 * (after.forces - before.forces) / steps,
          fluid_steps, static_cast<long long>(after.remeshes - before.remeshes),
          static_cast<long long>(after.deformation_remeshes - before.deformation_remeshes), steps);
      pfv::PfvTimings timed = after;
      timed.single_corrections -= before.single_corrections;
      timed.double_fallbacks -= before.double_fallbacks;
      timed.fluid_steps -= before.fluid_steps;
      std::printf("  solve: %s\n", pfv::solve_precision_summary(cfg.fluid, timed).c_str());
      timed.lagged_remeshes -= before.lagged_remeshes;
      timed.lag_waits -= before.lag_waits;
      timed.lag_wait_seconds -= before.lag_wait_seconds;
      timed.early_switches -= before.early_switches;
      timed.back_to_back_remeshes -= before.back_to_back_remeshes;
      timed.lag_step_loop_seconds -= before.lag_step_loop_seconds;
      if (cfg.fluid.remesh_lag > 0)
        std::printf("  %s\n", pfv::remesh_lag_summary(cfg.fluid, timed).c_str());
      std::printf("  factor: %.3g non-zeros, %.0f%% of them in the top separators (one thread)\n",
                  fluid->factor_nonzeros(), 100 * fluid->top_factor_share());
      std::printf("  remesh %.3f s (triangulation %.3f, geometry %.3f, assembly %.3f, analysis "
                  "%.3f, factorization %.3f); every %lld steps: %.3f ms/step amortized\n",
                  remesh, before.triangulation / meshes, before.geometry / meshes,
                  before.assembly / meshes, before.analysis / meshes, before.factorization / meshes,
                  static_cast<long long>(cfg.fluid.remesh_interval),
                  1e3 * remesh / cfg.fluid.remesh_interval);
      if (after.remeshes > before.remeshes)
        std::printf("  last remesh in the timed steps %.3f s (triangulation %.3f, geometry %.3f, "
                    "assembly %.3f, analysis %.3f, factorization %.3f)\n",
                    after.remesh_total(), after.triangulation, after.geometry, after.assembly,
                    after.analysis, after.factorization);
      const double amortized = coupled + remesh / cfg.fluid.remesh_interval;
      std::printf("coupled / dry: %.2f (%.2f with the remesh amortized); set-up with the first "
                  "mesh %.2f s; %.1f coupled steps/s\n",
                  coupled / dry, amortized / dry, setup, 1 / amortized);
    }
    std::printf("peak resident memory: %.0f MB\n", peak_rss_mb());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench-step_costs: %s\n", e.what());
    return 1;
  }
}
