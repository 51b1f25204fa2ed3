// bench-dem_shear: DEM step rate of the drained-shear scene.
//   bench-dem_shear CHECKPOINT.h5 [CONFIG.toml] [STEPS] [THREADS] [batched]
// Loads a compacted (or sheared) checkpoint, sets up the shear stage exactly as
// gouge-shear does (glue, 30° friction, plate drive, servo), and times STEPS steps
// after a warm-up for each thread count in THREADS (comma-separated, default "1,2"; a
// single count lets perf stat measure one configuration). Prints steps/s, particle-steps/s and the
// share of time in neighbour search, contact law, gather, integration and the servos.
// The contacts effect takes its direct path where the processor has AVX2 (contact/
// contact_direct.hpp); a fifth argument `batched` times the batched path instead.
#include "bench_scene.hpp"
#include "config/scene_config.hpp"
#include "core/parallel.hpp"
#include "dem/contact_effect.hpp"
#include "effects/simulation.hpp"
#include "effects/stage_context.hpp"
#include "io/checkpoint.hpp"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <omp.h>
#include <sstream>
#include <vector>

using namespace gouge;

int main(int argc, char** argv) {
  gouge::limit_blas_threads(); // as every stage does: the shell's setting changes no figure
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s CHECKPOINT.h5 [CONFIG.toml] [STEPS] [THREADS] [batched]\n",
                 argv[0]);
    return 1;
  }
  try {
    const int steps = argc > 3 ? std::atoi(argv[3]) : 3000;
    if (argc > 5 && std::string(argv[5]) != "batched") {
      std::fprintf(stderr, "bench-dem_shear: fifth argument '%s': expected 'batched'\n", argv[5]);
      return 1;
    }
    const bool batched = argc > 5;
    std::vector<int> thread_counts;
    {
      std::istringstream list(argc > 4 ? argv[4] : "1,2");
      for (std::string item; std::getline(list, item, ',');)
        if (std::atoi(item.c_str()) > 0) thread_counts.push_back(std::atoi(item.c_str()));
    }
    testing::BenchScene input = testing::load_bench_scene(argv[1], argc > 2 ? argv[2] : "");
    const SceneConfig& cfg = input.config;
    const CheckpointInfo& info = input.info;
    const Scene& base = input.scene;
    std::printf("bench-dem_shear: %zu particles from %s (stage %s), dt = %.3e s, %d steps\n"
                "  %s\n",
                base.particles.size(), argv[1], info.stage.c_str(), base.clock.dt, steps,
                testing::thread_environment().c_str());
    double rate1 = 0;
    for (int threads : thread_counts) {
      omp_set_num_threads(threads);
      Scene scene = base;
      Simulation sim(scene, build_effects(cfg.shear.effects, stage_context(cfg, scene, "shear"),
                                          "[shear] effects"));
      auto* contacts = sim.find<ContactEffect>();
      contacts->use_direct_path(!batched);
      for (int k = 0; k < 300; ++k)
        sim.step(); // warm-up: lists built, caches filled
      contacts->reset_timings();
      sim.reset_costs();
      const std::int64_t builds0 = contacts->neighbour_builds();
      // Process CPU time too: on a shared machine it leaves out the time other programs
      // held the core (for one thread, the steadier figure for comparing variants).
      const auto cpu_now = [] {
        timespec t;
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
        return t.tv_sec + 1e-9 * t.tv_nsec;
      };
      const double cpu0 = cpu_now();
      const auto t0 = std::chrono::steady_clock::now();
      for (int k = 0; k < steps; ++k)
        sim.step();
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double cpu = cpu_now() - cpu0;
      const double rate = steps / wall;
      if (threads == 1) rate1 = rate;
      std::int64_t touching = 0;
      for (const auto& c : scene.contacts)
        touching += c.touching();
      std::printf("threads %d: %.1f us/step (cpu %.1f us/step), %.0f steps/s, %.3g "
                  "particle-steps/s%s\n",
                  threads, 1e6 * wall / steps, 1e6 * cpu / steps, rate,
                  rate * scene.particles.size(),
                  threads > 1 && rate1 > 0
                      ? (" (speed-up " + std::to_string(rate / rate1).substr(0, 4) + ")").c_str()
                      : "");
      const auto& t = contacts->timings();
      std::printf("  candidate pairs %zu, touching %lld, neighbour rebuilds %lld, %s path\n",
                  scene.contacts.size(), static_cast<long long>(touching),
                  static_cast<long long>(contacts->neighbour_builds() - builds0),
                  contacts->direct_path() ? "direct (AVX2)" : "batched");
      std::printf("  share: neighbour search %.1f%%, contact law %.1f%%, gather %.1f%%",
                  100 * t.neighbour_search / wall, 100 * t.contact_law / wall,
                  100 * t.gather / wall);
      for (const auto& c : sim.costs())
        if (c.name != "contacts")
          std::printf(", %s %.1f%%", c.name.c_str(), 100 * c.seconds / wall);
      std::printf("\n");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench-dem_shear: %s\n", e.what());
    return 1;
  }
}
