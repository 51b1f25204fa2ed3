// The mixed-precision tests' pressure problem (mixed_precision_solve_test,
// single_factorization_solve_test): one packing, one step's data, one solve.
#pragma once

#include "packings.hpp"
#include "pfv/pore_network_builder.hpp"
#include "pfv/pressure_solver.hpp"

#include <algorithm>
#include <omp.h>
#include <random>
#include <vector>

namespace gouge::pfv::testing {

/// The paper's fluid on a 1,500-sphere packing: water storage at the paper's
/// time step, the bottom plate at 1 MPa, the top closed, and a pressure field
/// a step old (a smooth profile plus noise) with random volume rates, so that
/// the previous pressures are a near but not exact solution, as in a run.
struct Problem {
  PoreNetwork net;
  std::vector<double> storage, old_pressure, volume_rate;
  PressureBoundary bc;
};

inline Problem make_problem() {
  testing::RandomPackingSpec spec;
  spec.count = 1500;
  spec.cell = 1.1e-3;
  const Scene s = testing::random_packing(spec);
  Problem p;
  p.net = build_pore_network(mesh_frame_of(s), {});
  const std::size_t nc = p.net.cell_count();
  const double dt = 2.7e-8, bulk_modulus = 2.2e9;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  p.storage.resize(nc);
  p.old_pressure.resize(nc);
  p.volume_rate.resize(nc);
  const double height = s.gap();
  for (std::size_t c = 0; c < nc; ++c) {
    p.storage[c] = p.net.fluid_volume[c] / (bulk_modulus * dt);
    const double y = std::clamp(p.net.centre[c].y() / height, 0.0, 1.0);
    p.old_pressure[c] = 1e6 * (1 - y) * (1 - y) + 1e3 * u(rng);
    p.volume_rate[c] = 1e-3 * p.net.fluid_volume[c] * u(rng); // 0.1% per ms
  }
  p.bc.plate_dirichlet = {true, false};
  p.bc.plate_pressure = {1e6, 0};
  return p;
}

inline std::vector<double> solve(const Problem& p, const SolvePrecision& precision, int threads = 1,
                                 PressureSolver* out = nullptr) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  PressureSolver local;
  PressureSolver& solver = out ? *out : local;
  solver.set_precision(precision);
  solver.prepare(p.net, p.storage, p.bc.plate_dirichlet);
  std::vector<double> pressure(p.net.cell_count());
  solver.solve(p.net, p.old_pressure, p.volume_rate, p.bc, pressure);
  omp_set_num_threads(saved);
  return pressure;
}

} // namespace gouge::pfv::testing
