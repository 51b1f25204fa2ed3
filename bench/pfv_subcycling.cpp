// bench-pfv_subcycling: what sub-cycling the fluid ([fluid].solve_interval)
// and keeping the mesh longer ([fluid].remesh_interval) cost in accuracy. A
// dense packing of ~500 spheres with frictionless springs (the paper's
// modulus and time step, water) is shaken and its bottom plate's pressure is
// raised to 0.1 MPa at t = 0 (the injection's step); every variant runs the
// same steps and is compared with solve_interval = 1, remesh_interval = 100.
#include "core/parallel.hpp"
#include "core/random.hpp"
#include "pfv/pfv_effect.hpp"

// The dense packing and the spring DEM of the PFV tests.
#include "packings.hpp"

#include <cmath>
#include <cstdio>
#include <tuple>

using namespace gouge;

namespace {

struct Result {
  std::vector<Vec3> position;
  double mean_pressure = 0;
  double plate_force = 0;
};

Result run(const Scene& start, std::int64_t solve_interval, std::int64_t remesh_interval, int steps,
           double nudge = 0) {
  Scene s = start;
  s.particles.velocity[0].x() *= 1 + nudge; // a control: how fast do trajectories diverge anyway?
  FluidParams fp;
  fp.solve_interval = solve_interval;
  fp.remesh_interval = remesh_interval;
  pfv::PfvEffect fluid(fp, s);
  fluid.set_plate_pressure(kBottom, 1e5);
  for (int i = 0; i < steps; ++i) {
    fluid.before_forces(s);
    pfv::testing::add_spring_forces(s, 1e9);
    fluid.add_forces(s);
    pfv::testing::leapfrog(s);
  }
  return {s.particles.position, fluid.pressure_stats().mean, fluid.plate_forces()[kTop].y()};
}

} // namespace

int main(int argc, char** argv) {
  gouge::limit_blas_threads(); // as every stage does: the shell's setting changes no figure
  const int steps = argc > 1 ? std::stoi(argv[1]) : 1000;
  pfv::testing::RandomPackingSpec spec;
  spec.count = 500;
  spec.cell = 0.5e-3;
  Scene s = pfv::testing::random_packing(spec);
  double rmin = 1;
  for (double r : s.particles.radius)
    rmin = std::min(rmin, r);
  s.clock.dt = 0.5 * rmin * std::sqrt(2600 / 1e9);
  Random rng(3);
  for (Vec3& v : s.particles.velocity)
    v = 0.05 * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));

  const Result ref = run(s, 1, 100, steps);
  double moved = 0;
  for (std::size_t i = 0; i < ref.position.size(); ++i)
    moved = std::max(moved, s.cell.shortest(ref.position[i] - s.particles.position[i]).norm());
  std::printf("%zu spheres, %d steps of %.3g s; reference: mean P %.6g Pa, top plate fluid force "
              "%.6g N, largest displacement %.3g m\n",
              s.particles.size(), steps, s.clock.dt, ref.mean_pressure, ref.plate_force, moved);
  std::printf("solve_interval remesh_interval  mean P rel.err  plate force rel.err  max position "
              "err / max displacement\n");
  for (auto [si, ri, nudge] : {std::tuple<int, int, double>{1, 100, 1e-12},
                               {1, 1000, 0},
                               {2, 100, 0},
                               {5, 100, 0},
                               {10, 100, 0},
                               {20, 100, 0},
                               {50, 100, 0},
                               {20, 1000, 0}}) {
    if (nudge != 0) std::printf("(control: solve_interval 1 with one velocity changed by 1e-12)\n");
    const Result r = run(s, si, ri, steps, nudge);
    double err = 0;
    for (std::size_t i = 0; i < r.position.size(); ++i)
      err = std::max(err, s.cell.shortest(r.position[i] - ref.position[i]).norm());
    std::printf("%14d %15d  %14.3e  %19.3e  %.3e\n", si, ri,
                std::abs(r.mean_pressure / ref.mean_pressure - 1),
                std::abs(r.plate_force / ref.plate_force - 1), err / moved);
  }
  return 0;
}
