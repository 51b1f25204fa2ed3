// bench-pfv [checkpoint.h5] [steps]: cost of the pfv effect on a packing (a
// checkpoint's, or a generated dense packing of 12,000 spheres), with 1 and 2
// threads: the remesh broken into triangulation, geometry, assembly,
// analysis and factorization, and the fluid step into volume update, solve and
// forces, by the double-precision and the mixed-precision solve, the latter with the
// double and with the single-precision factorization (with the difference of their
// last pressures from the double solve's). The particles move by small random velocities (no DEM)
// so that every fluid step solves a real right-hand side.
#include "core/parallel.hpp"
#include "core/random.hpp"
#include "pfv/pfv_effect.hpp"

// The dense packing generator of the PFV tests (jittered grid + overlap relaxation).
#include "bench_scene.hpp"
#include "packings.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <omp.h>
#include <string>

using namespace gouge;

namespace {

/// One benchmark run; returns the last step's pore pressures.
std::vector<double> run(const Scene& start, int threads, int steps, bool mixed,
                        bool single_factorization, const std::vector<double>* reference) {
  omp_set_num_threads(threads);
  Scene s = start;
  double rmin = 1;
  for (double r : s.particles.radius)
    rmin = std::min(rmin, r);
  s.clock.dt = 0.5 * rmin * std::sqrt(2600 / 1e9); // the paper's step
  Random rng(11);
  for (Vec3& v : s.particles.velocity)
    v = 0.01 * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));

  FluidParams fp;
  fp.solve_interval = 1;
  fp.remesh_interval = steps; // one in-loop remesh at the end
  fp.remesh_strain_tolerance = 1e9;
  fp.mixed_precision_solve = mixed;
  fp.single_factorization = single_factorization;
  const auto t0 = std::chrono::steady_clock::now();
  pfv::PfvEffect fluid(fp, s);
  const double build = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const pfv::PfvTimings first = fluid.timings();

  auto advance = [&] {
    fluid.before_forces(s);
    fluid.add_forces(s);
    for (std::size_t i = 0; i < s.particles.size(); ++i) {
      s.particles.position[i] =
          s.cell.wrap(s.particles.position[i] + s.particles.velocity[i] * s.clock.dt);
      s.particles.force[i] = Vec3::Zero();
    }
    ++s.clock.step;
  };
  advance(); // starts the fluid clock
  advance(); // first fluid step: assembly, analysis, factorization
  const pfv::PfvTimings factor = fluid.timings();
  const auto t1 = std::chrono::steady_clock::now();
  for (int i = 0; i < steps - 2; ++i)
    advance();
  const double loop = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  const pfv::PfvTimings& t = fluid.timings();
  const std::vector<double> last(fluid.pressure().begin(), fluid.pressure().end());
  const double corrections = static_cast<double>(t.single_corrections - factor.single_corrections);
  const std::int64_t fallbacks = t.double_fallbacks - factor.double_fallbacks;
  const double n_fluid = static_cast<double>(t.fluid_steps - 1);
  const double vol = (t.volume_update - factor.volume_update) / n_fluid;
  const double solve = (t.solve - factor.solve) / n_fluid;
  const double forces = (t.forces - factor.forces) / n_fluid;
  advance(); // the remesh at remesh_interval
  const pfv::PfvTimings& r = fluid.timings();

  std::printf("threads %d, %s solve, %s factorization: %zu particles, %zu cells, %zu unknowns, "
              "factor nnz %.3g\n",
              threads, mixed ? "mixed-precision" : "double-precision",
              single_factorization ? "single" : "double", s.particles.size(), fluid.cell_count(),
              fluid.unknowns(), fluid.factor_nonzeros());
  std::printf("  first build (constructor) %.3f s: triangulation %.3f s, geometry %.3f s\n", build,
              first.triangulation, first.geometry);
  std::printf("  first factorization: assembly %.3f s, analysis %.3f s, factorization %.3f s\n",
              factor.assembly, factor.analysis, factor.factorization);
  std::printf("  in-loop remesh %.3f s: triangulation %.3f, geometry %.3f, assembly %.3f, "
              "analysis %.3f, factorization %.3f\n",
              r.remesh_total(), r.triangulation, r.geometry, r.assembly, r.analysis,
              r.factorization);
  std::printf("  fluid step %.3f ms: volume update %.3f ms, solve %.3f ms, forces %.3f ms "
              "(loop %.3f ms per step)\n",
              1e3 * (vol + solve + forces), 1e3 * vol, 1e3 * solve, 1e3 * forces,
              1e3 * loop / (steps - 2));
  for (int si : {1, 10, 20, 50})
    std::printf(
        "  per DEM step with solve_interval %2d: %.3f ms (+ remesh every 1000 steps: %.3f ms)\n",
        si, 1e3 * (vol + solve + forces) / si,
        1e3 * ((vol + solve + forces) / si + r.remesh_total() / 1000));
  if (mixed) {
    std::printf("  mixed solve: %.2f single-precision corrections per fluid step, %lld double "
                "fallbacks in %.0f steps, %lld double factorizations\n",
                corrections / n_fluid, static_cast<long long>(fallbacks), n_fluid,
                static_cast<long long>(r.double_factorizations));
    if (reference && reference->size() == last.size()) {
      // The same trajectory (prescribed velocities), so the double run's last
      // pressures are the reference of the mixed run's.
      double diff = 0, scale = 0;
      for (std::size_t c = 0; c < last.size(); ++c) {
        diff = std::max(diff, std::abs(last[c] - (*reference)[c]));
        scale = std::max(scale, std::abs((*reference)[c]));
      }
      std::printf(
          "  mixed vs double, last step: max |dP| %.3g Pa, max |P| %.3g Pa (%.2g relative)\n", diff,
          scale, scale > 0 ? diff / scale : 0.0);
    }
  }
  return last;
}

} // namespace

int main(int argc, char** argv) {
  gouge::limit_blas_threads(); // as every stage does: the shell's setting changes no figure
  const Scene scene =
      testing::checkpoint_or_dense_packing(argc > 1 ? argv[1] : nullptr, "bench-pfv");
  const int steps = argc > 2 ? std::stoi(argv[2]) : 50;
  std::printf("porosity %.4f, gap %.4g m\n", pfv::testing::porosity(scene), scene.gap());
  for (int threads : {1, 2}) {
    const std::vector<double> reference = run(scene, threads, steps, false, false, nullptr);
    run(scene, threads, steps, true, false, &reference);
    run(scene, threads, steps, true, true, &reference);
  }
  return 0;
}
