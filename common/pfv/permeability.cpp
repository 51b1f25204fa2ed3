#include "pfv/permeability.hpp"

#include "pfv/fluid_forces.hpp"
#include "pfv/pore_network_builder.hpp"
#include "pfv/pressure_solver.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace gouge::pfv {

namespace {
/// The slab of height y (clamped to the first and last: power centres of flat cells can
/// lie a little outside the gap).
int slab_of(double y, double y_bottom, double gap, int slabs) {
  const int b = static_cast<int>(std::floor((y - y_bottom) / gap * slabs));
  return std::clamp(b, 0, slabs - 1);
}
} // namespace

PermeabilityResult measure_permeability(const PoreNetwork& net, int slabs) {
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

  r.profile.resize(static_cast<std::size_t>(std::max(slabs, 0)));
  for (int b = 0; b < slabs; ++b) {
    r.profile[b].y_low = f.plate_y[kBottom] + gap * b / slabs;
    r.profile[b].y_high = f.plate_y[kBottom] + gap * (b + 1) / slabs;
  }
  std::vector<int> cell_slab(slabs > 0 ? nc : 0);
  if (slabs > 0) {
    std::vector<double> v_fluid(slabs, 0.0), v_region(slabs, 0.0);
    for (std::size_t c = 0; c < nc; ++c) {
      const int b = cell_slab[c] = slab_of(net.centre[c].y(), f.plate_y[kBottom], gap, slabs);
      v_fluid[b] += net.fluid_volume[c];
      v_region[b] += net.region_volume[c];
      ++r.profile[b].cells;
    }
    for (int b = 0; b < slabs; ++b)
      r.profile[b].porosity = v_region[b] > 0 ? v_fluid[b] / v_region[b] : 0.0;
  }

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
    // Each slab's gradient: the least-squares slope of p against y over its free cells,
    // weighted by fluid volume (the imposed cells along the plates are left out).
    std::vector<std::array<double, 5>> sums(slabs, {0, 0, 0, 0, 0}); // w, wy, wp, wyy, wyp
    std::vector<std::size_t> free_cells(slabs, 0);
    for (std::size_t c = 0; c < cell_slab.size(); ++c) { // cell_slab is empty without slabs
      if (solver.is_known(c)) continue;
      const double w = net.fluid_volume[c], y = net.centre[c].y();
      auto& s = sums[cell_slab[c]];
      s[0] += w, s[1] += w * y, s[2] += w * p[c], s[3] += w * y * y, s[4] += w * y * p[c];
      ++free_cells[cell_slab[c]];
    }
    for (int b = 0; b < slabs; ++b) {
      const auto& s = sums[b];
      const double my = s[1] / s[0], mp = s[2] / s[0];
      const double var = s[3] / s[0] - my * my, slope = (s[4] / s[0] - my * mp) / var;
      // A slab needs enough free cells spread in y for a slope.
      r.profile[b].ky = free_cells[b] >= 16 && var > 0 && slope < 0
                            ? r.inflow * viscosity / (lx * lz * -slope)
                            : std::nan("");
    }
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
      std::vector<double> q_slab(slabs, 0.0);
      const double y_mid = 0.5 * (f.plate_y[kBottom] + f.plate_y[kTop]);
      for (std::size_t t = 0; t < nt; ++t) {
        const double qt = net.conductance[t] * drop[t] * net.throat_shift[t][axis == 0 ? 0 : 1];
        q += qt;
        const auto [a, b] = net.throat_cells[t];
        const double y = 0.5 * (net.centre[a].y() + net.centre[b].y());
        if (std::abs(y - y_mid) < 0.25 * gap) q_core += qt;
        if (slabs > 0) q_slab[slab_of(y, f.plate_y[kBottom], gap, slabs)] += qt;
      }
      const double width = axis == 0 ? lz : lx;
      for (int b = 0; b < slabs; ++b)
        (axis == 0 ? r.profile[b].kx : r.profile[b].kz) =
            q_slab[b] * viscosity / (gap / slabs * width * (dp / gap));
      (axis == 0 ? r.kx : r.kz) = q * viscosity / (gap * width * (dp / gap));
      (axis == 0 ? r.kx_core : r.kz_core) = q_core * viscosity / (0.5 * gap * width * (dp / gap));
    }
  }
  return r;
}

} // namespace gouge::pfv
