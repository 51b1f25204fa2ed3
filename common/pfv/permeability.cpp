#include "pfv/permeability.hpp"

#include "pfv/fluid_forces.hpp"
#include "pfv/pore_network_builder.hpp"
#include "pfv/pressure_solver.hpp"

#include <cmath>

namespace gouge::pfv {

PermeabilityResult measure_permeability(const PoreNetwork& net) {
  const double viscosity = net.viscosity;
  PermeabilityResult r;
  const std::size_t nc = net.cell_count(), nt = net.throat_count();
  r.cells = nc;
  r.throats = nt;
  const MeshFrame& f = net.frame;
  const double lx = f.cell_size.x(), lz = f.cell_size.z();
  const double gap = f.plate_y[kTop] - f.plate_y[kBottom];
  double v_solid = 0;
  for (double rad : f.radius)
    v_solid += 4.0 / 3.0 * M_PI * rad * rad * rad;
  r.porosity = 1.0 - v_solid / layer_volume(f);
  double vf = 0, vr = 0;
  for (std::size_t c = 0; c < nc; ++c) {
    vf += net.fluid_volume[c];
    vr += net.region_volume[c];
  }
  r.fluid_porosity = vf / vr;

  const std::vector<double> zero(nc, 0.0);
  std::vector<double> p(nc, 0.0), drop(nt, 0.0);
  // The pressure scale is irrelevant in a linear problem; 1 Pa per gap keeps numbers plain.
  const double dp = 1.0;

  {
    PressureSolver solver;
    solver.prepare(net, zero, {true, true});
    PressureBoundary bc;
    bc.plate_dirichlet = {true, true};
    bc.plate_pressure = {dp, 0.0};
    solver.solve(net, zero, zero, bc, p);
    throat_pressure_drops(net, p, bc.gradient, drop);
    // Flow out of the bottom's known cells and into the top's, through throats to other cells.
    for (std::size_t t = 0; t < nt; ++t) {
      const auto [a, b] = net.throat_cells[t];
      const double q = net.conductance[t] * drop[t]; // from a to b
      const bool a_bottom = solver.is_known(a) && net.touches_plate(a, kBottom);
      const bool b_bottom = solver.is_known(b) && net.touches_plate(b, kBottom);
      const bool a_top = solver.is_known(a) && !a_bottom;
      const bool b_top = solver.is_known(b) && !b_bottom;
      if (a_bottom && !b_bottom) r.inflow += q;
      if (b_bottom && !a_bottom) r.inflow -= q;
      if (b_top && !a_top) r.outflow += q;
      if (a_top && !b_top) r.outflow -= q;
    }
    r.ky = r.inflow * viscosity * gap / (lx * lz * dp);
  }
  {
    PressureSolver solver;
    solver.prepare(net, zero, {false, false}, 0);
    for (int axis : {0, 2}) {
      PressureBoundary bc;
      bc.gradient[axis] = -dp / gap; // flow along +axis
      solver.solve(net, zero, zero, bc, p);
      throat_pressure_drops(net, p, bc.gradient, drop);
      double q = 0, q_core = 0;
      const double y_mid = 0.5 * (f.plate_y[kBottom] + f.plate_y[kTop]);
      for (std::size_t t = 0; t < nt; ++t) {
        const double qt = net.conductance[t] * drop[t] * net.throat_shift[t][axis == 0 ? 0 : 1];
        q += qt;
        const auto [a, b] = net.throat_cells[t];
        if (std::abs(0.5 * (net.centre[a].y() + net.centre[b].y()) - y_mid) < 0.25 * gap)
          q_core += qt;
      }
      const double width = axis == 0 ? lz : lx;
      (axis == 0 ? r.kx : r.kz) = q * viscosity / (gap * width * (dp / gap));
      (axis == 0 ? r.kx_core : r.kz_core) = q_core * viscosity / (0.5 * gap * width * (dp / gap));
    }
  }
  return r;
}

} // namespace gouge::pfv
