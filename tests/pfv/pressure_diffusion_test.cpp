// The compressible flow of SI eq. 8 with the skeleton fixed and moving.
#include "packings.hpp"
#include "pfv/permeability.hpp"
#include "pfv/pfv_effect.hpp"
#include "pfv/pore_network_builder.hpp"
#include "pfv/pressure_solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace gouge::pfv {
namespace {

MeshFrame frame_of(const Scene& s) {
  return mesh_frame_of(s);
}

/// Degree of consolidation of a layer drained at one face, impervious at the
/// other, from a uniform initial pressure: U = 1 - sum 8 / ((2m+1)^2 pi^2) exp(-M^2 T).
double degree_of_decay(double time_factor) {
  double s = 0;
  for (int m = 0; m < 200; ++m) {
    const double big_m = std::numbers::pi * (2 * m + 1) / 2;
    s += 2 / (big_m * big_m) * std::exp(-big_m * big_m * time_factor);
  }
  return 1 - s;
}

// One-dimensional diffusion: P = 0 imposed at the bottom plate's cells, no
// flux at the top, uniform P0 at t = 0, skeleton fixed. The network's mean
// pressure (weighted by V_f) must decay as the series solution with
// c = k_y K_f / (mu n), n the fluid porosity of the cells and k_y the
// network's own permeability across the layer. Backward Euler with 400 steps
// per H^2/c and a layer ~25 diameters tall (the drained prisms along the plate
// are ~2% of it) keep the error well under the 5% asked at each quarter of H^2/c.
TEST(PressureDiffusion, LayerDecaysAsTheSeriesSolution) {
  testing::RandomPackingSpec spec;
  spec.count = 500;
  spec.cell = 0.5e-3;
  const Scene s = testing::random_packing(spec);
  const PoreNetwork net = build_pore_network(frame_of(s), {});
  const double mu = 1e-3, kf = 1e5;
  const PermeabilityResult perm = measure_permeability(net);
  const double h = s.gap();
  const double c = perm.ky * kf / (mu * perm.fluid_porosity);
  const double tau = h * h / c;
  const int steps_per_tau = 400;
  const double dt = tau / steps_per_tau;

  const std::size_t nc = net.cell_count();
  std::vector<double> storage(nc), p(nc, 1.0), rate(nc, 0.0);
  double vf = 0;
  for (std::size_t cell = 0; cell < nc; ++cell) {
    storage[cell] = net.fluid_volume[cell] / (kf * dt);
    vf += net.fluid_volume[cell];
  }
  PressureSolver solver;
  solver.prepare(net, storage, {true, false});
  PressureBoundary bc;
  bc.plate_dirichlet = {true, false};
  for (int step = 1; step <= steps_per_tau; ++step) {
    solver.solve(net, p, rate, bc, p);
    if (step % (steps_per_tau / 4) == 0) {
      double mean = 0;
      for (std::size_t cell = 0; cell < nc; ++cell)
        mean += p[cell] * net.fluid_volume[cell];
      const double u = 1 - mean / vf, t_factor = static_cast<double>(step) / steps_per_tau;
      const double expected = degree_of_decay(t_factor);
      std::printf("T = %.2f  U = %.4f  series %.4f\n", t_factor, u, expected);
      EXPECT_NEAR(u / expected, 1.0, 0.05) << "at T = " << t_factor;
    }
  }
}

// Undrained compression: a closed packing (both plates impervious) squeezed
// affinely along y by a volumetric strain eps keeps its fluid mass, so once
// the flow has equilibrated the pressure is uniform and
// dP = K_f dV_f / V_f = K_f eps / n, n = sum V_f / sum V_region of the cells
// (the sphere sectors keep their volume in total). The floors of V_f in the
// thinnest cells are the only departure; 2% is asked.
TEST(PressureDiffusion, UndrainedCompressionGivesKfStrainOverPorosity) {
  Scene s = testing::random_packing({});
  FluidParams fp;
  fp.remesh_interval = 1000000;
  fp.remesh_strain_tolerance = 10;
  s.clock.dt = 1e-7;
  PfvEffect fluid(fp, s);
  fluid.before_forces(s); // starts the clock of the fluid
  double vf = 0, vr = 0;
  for (std::size_t c = 0; c < fluid.cell_count(); ++c) {
    vf += fluid.network().fluid_volume[c];
    vr += fluid.network().region_volume[c];
  }
  const double n = vf / vr, eps = 1e-4;
  const double y0 = s.plates[kBottom].position.y();
  for (Vec3& x : s.particles.position)
    x.y() = y0 + (x.y() - y0) * (1 - eps);
  s.plates[kTop].position.y() = y0 + (s.plates[kTop].position.y() - y0) * (1 - eps);
  for (int step = 1; step <= 20; ++step) {
    s.clock.step = step;
    fluid.before_forces(s);
  }
  const PressureStats st = fluid.pressure_stats();
  const double expected = fluid.bulk_modulus() * eps / n;
  std::printf("dP = %.6g (min %.6g max %.6g), K_f eps / n = %.6g\n", st.mean, st.min, st.max,
              expected);
  EXPECT_NEAR(st.mean / expected, 1.0, 0.02);
  EXPECT_LT((st.max - st.min) / st.mean, 1e-6);
}

// With Dirichlet data only (no volume change) the pressure matrix is an
// M-matrix, so each new pressure is a weighted mean of old and imposed ones:
// every cell stays within the imposed range, here at water's modulus and the
// paper's time step (to 1e-9 of the range: round-off of the direct solve).
TEST(PressureDiffusion, DirichletOnlyStaysWithinImposedRange) {
  Scene s = testing::random_packing({});
  FluidParams fp;
  double rmin = 1;
  for (double r : s.particles.radius)
    rmin = std::min(rmin, r);
  s.clock.dt = 0.5 * rmin * std::sqrt(2600 / 1e9);
  PfvEffect fluid(fp, s);
  fluid.set_plate_pressure(kBottom, 0.0);
  fluid.set_plate_pressure(kTop, 3e5);
  fluid.before_forces(s);
  for (int step = 1; step <= 30; ++step) {
    s.clock.step = step;
    if (step == 15) fluid.set_plate_pressure(kBottom, 1e5);
    fluid.before_forces(s);
    const PressureStats st = fluid.pressure_stats();
    EXPECT_GE(st.min, -1e-9 * 3e5);
    EXPECT_LE(st.max, 3e5 * (1 + 1e-9));
  }
}

} // namespace
} // namespace gouge::pfv
