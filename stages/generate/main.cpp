// gouge-generate: a loose random sample of [sample] count spheres in a periodic box
// between two plates.
#include "core/errors.hpp"
#include "dem/loose_packing.hpp"
#include "io/checkpoint.hpp"
#include "io/stage_io.hpp"

#include <cstdio>

using namespace gouge;

int main(int argc, char** argv) {
  StageSpec spec{.program = "gouge-generate",
                 .description = "Generate a loose random sphere sample ([sample] section)",
                 .needs_in = false};
  return run_stage(argc, argv, spec, [](const StageOptions& o) {
    StageInput in = open_stage(o, {});
    Scene scene = generate_loose_packing(in.config.sample, in.config.file, interrupt_requested);
    write_checkpoint(o.out, scene, output_info(in.config, "generate"));
    if (!o.quiet) {
      double dmin = 1e300, dmax = 0;
      for (double r : scene.particles.radius) {
        dmin = std::min(dmin, 2 * r);
        dmax = std::max(dmax, 2 * r);
      }
      std::fprintf(
          stderr,
          "[generate] %zu spheres, diameters %.4g..%.4g m, box %.4g x %.4g x %.4g m -> %s\n",
          scene.particles.size(), dmin, dmax, scene.cell.size.x(), scene.gap(), scene.cell.size.z(),
          o.out.c_str());
    }
  });
}
