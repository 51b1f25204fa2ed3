#include "pfv/pore_network_builder.hpp"

#include "core/errors.hpp"
#include "core/parallel.hpp"
#include "pfv/periodic_triangulation.hpp"
#include "pfv/pore_geometry.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

namespace gouge::pfv {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Throats from the neighbour table: each facet once, linked from both cells.
void build_throats(PoreNetwork& net) {
  const auto& cells = net.topology.cells;
  const auto& nb = net.topology.neighbours;
  const std::size_t nc = cells.size();
  net.cell_throat.assign(nc, {-1, -1, -1, -1});
  auto facet_matches = [&](std::size_t a, int ja, std::size_t b, int jb, int sx, int sz) {
    // The facet of a, translated by -s, must be the facet of b (as a vertex set).
    int found = 0;
    for (int u = 0; u < 3; ++u) {
      MeshVertex v = cells[a][kFacetVertex[ja][u]];
      if (!v.is_plate()) {
        v.sx = static_cast<std::int16_t>(v.sx - sx);
        v.sz = static_cast<std::int16_t>(v.sz - sz);
      }
      for (int w = 0; w < 3; ++w)
        found += cells[b][kFacetVertex[jb][w]] == v;
    }
    return found == 3;
  };
  for (std::size_t a = 0; a < nc; ++a) {
    for (int j = 0; j < 4; ++j) {
      const Neighbour& n = nb[a][j];
      const std::size_t b = static_cast<std::size_t>(n.cell);
      const bool owner = a < b || (a == b && (n.sx > 0 || (n.sx == 0 && n.sz > 0)));
      if (!owner) continue;
      const auto t = static_cast<std::int32_t>(net.throat_cells.size());
      net.throat_cells.push_back({static_cast<std::int32_t>(a), n.cell});
      net.throat_shift.push_back({n.sx, n.sz});
      net.cell_throat[a][j] = 2 * t;
      int jb = -1;
      for (int k = 0; k < 4 && jb < 0; ++k) {
        const Neighbour& m = nb[b][k];
        if (static_cast<std::size_t>(m.cell) == a && m.sx == -n.sx && m.sz == -n.sz &&
            net.cell_throat[b][k] < 0 && !(b == a && k == j) &&
            facet_matches(a, j, b, k, n.sx, n.sz))
          jb = k;
      }
      if (jb < 0)
        throw NumericalError("pfv: inconsistent periodic triangulation: cell " + std::to_string(b) +
                             " does not see cell " + std::to_string(a) + " back");
      net.cell_throat[b][jb] = 2 * t + 1;
    }
  }
}

/// YADE's clampKValues (FlowBoundingSphere and PeriodicFlow::computePermeability, with
/// its default permeabilityFactor 1): globalK = L_mean sum V_pore / (sum S_solid 8 mu),
/// then max(min_ratio globalK, min(k, max_ratio globalK)) for every throat. YADE visits
/// each facet from both of its cells, plate facets included; here each throat counts
/// once, which leaves the mean and the ratio of the sums as they are. Sums in throat
/// order: the same bits on any thread count.
void clamp_conductances(PoreNetwork& net, const std::vector<double>& pore_volume,
                        const std::vector<double>& solid_surface, const ConductanceClamp& c) {
  const std::size_t nt = net.throat_count();
  double length = 0, volume = 0, surface = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    length += net.throat_length[t];
    volume += pore_volume[t];
    surface += solid_surface[t];
  }
  if (nt == 0 || !(surface > 0)) return;
  const double global = length / static_cast<double>(nt) * volume / (surface * 8 * net.viscosity);
  const double low = c.min_ratio * global, high = c.max_ratio * global;
  net.clamp.global_conductance = global;
  for (double& k : net.conductance) {
    if (k < low) {
      k = low;
      ++net.clamp.raised;
    } else if (k > high) {
      k = high;
      ++net.clamp.lowered;
    }
  }
}

void compute_geometry(PoreNetwork& net, const NetworkOptions& opt) {
  const auto& cells = net.topology.cells;
  const auto nc = static_cast<std::int64_t>(cells.size());
  net.plate_mask.assign(nc, 0);
  net.centre.assign(nc, Vec3::Zero());
  net.region_volume.assign(nc, 0);
  net.fluid_volume.assign(nc, 0);
  net.plate_area.assign(nc, 0);
#pragma omp parallel for schedule(static) if (nc >= min_parallel_items())
  for (std::int64_t c = 0; c < nc; ++c) {
    std::uint8_t mask = 0;
    for (const MeshVertex& v : cells[c])
      if (v.is_plate()) mask |= static_cast<std::uint8_t>(1u << v.plate());
    net.plate_mask[c] = mask;
    net.centre[c] = power_centre(net.frame, cells[c]);
    const CellVolume v = cell_volume(net.frame, cells[c], opt.min_fluid_fraction);
    net.region_volume[c] = v.region;
    net.fluid_volume[c] = v.fluid;
    net.plate_area[c] = plate_face_area(net.frame, cells[c]);
  }

  const auto nt = static_cast<std::int64_t>(net.throat_cells.size());
  net.throat_particle.assign(nt, {-1, -1, -1});
  net.throat_normal.assign(nt, Vec3::Zero());
  net.throat_area.assign(nt, 0);
  net.throat_fluid_area.assign(nt, 0);
  net.throat_hydraulic_radius.assign(nt, 0);
  net.throat_length.assign(nt, 0);
  net.conductance.assign(nt, 0);
  net.throat_section_area.assign(nt, {0, 0, 0});
  net.throat_drag_area.assign(nt, {0, 0, 0});
  // The facet index of each throat in its owner cell a.
  std::vector<std::int8_t> facet_of(nt, -1);
  // The clamp's sums, per throat (the loop below is parallel).
  std::vector<double> pore_volume(opt.clamp.enabled ? nt : 0),
      solid_surface(opt.clamp.enabled ? nt : 0);
  for (std::int64_t c = 0; c < nc; ++c)
    for (int j = 0; j < 4; ++j)
      if (net.cell_throat[c][j] >= 0 && (net.cell_throat[c][j] & 1) == 0)
        facet_of[net.cell_throat[c][j] / 2] = static_cast<std::int8_t>(j);
#pragma omp parallel for schedule(static) if (nt >= min_parallel_items())
  for (std::int64_t t = 0; t < nt; ++t) {
    const auto [a, b] = net.throat_cells[t];
    const auto [sx, sz] = net.throat_shift[t];
    const ThroatGeometry g =
        throat_geometry(net.frame, cells[a], facet_of[t], net.centre[a],
                        net.centre[b] + net.frame.shift(sx, sz), opt.min_fluid_fraction);
    net.throat_particle[t] = g.particle;
    net.throat_normal[t] = g.normal;
    net.throat_area[t] = g.area;
    net.throat_fluid_area[t] = g.fluid_area;
    net.throat_hydraulic_radius[t] = g.hydraulic_radius;
    net.throat_length[t] = g.length;
    net.conductance[t] = throat_conductance(g, opt.viscosity);
    if (opt.clamp.enabled) {
      pore_volume[t] = g.pore_volume;
      solid_surface[t] = g.solid_surface;
    }
    for (int k = 0; k < 3; ++k) {
      net.throat_section_area[t][k] = g.section[k];
      net.throat_drag_area[t][k] = g.fluid_area * g.solid_share[k];
    }
  }

  if (opt.clamp.enabled) clamp_conductances(net, pore_volume, solid_surface, opt.clamp);

  // Per particle, its facet slots in throat order (a fixed gather order).
  const std::size_t np = net.frame.position.size();
  net.particle_slot_offset.assign(np + 1, 0);
  for (std::int64_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k)
      if (net.throat_particle[t][k] >= 0) ++net.particle_slot_offset[net.throat_particle[t][k] + 1];
  for (std::size_t p = 0; p < np; ++p)
    net.particle_slot_offset[p + 1] += net.particle_slot_offset[p];
  net.particle_slot.assign(net.particle_slot_offset[np], 0);
  std::vector<std::int32_t> fill(net.particle_slot_offset.begin(),
                                 net.particle_slot_offset.end() - 1);
  for (std::int64_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k)
      if (const std::int32_t p = net.throat_particle[t][k]; p >= 0)
        net.particle_slot[fill[p]++] = static_cast<std::int32_t>(3 * t + k);
  net.particle_slot_throat.resize(net.particle_slot.size());
  net.particle_slot_force.resize(net.particle_slot.size());
  for (std::size_t q = 0; q < net.particle_slot.size(); ++q) {
    const std::int32_t t = net.particle_slot[q] / 3, k = net.particle_slot[q] % 3;
    net.particle_slot_throat[q] = t;
    net.particle_slot_force[q] =
        (net.throat_section_area[t][k] + net.throat_drag_area[t][k]) * net.throat_normal[t];
  }
}

} // namespace

PoreNetwork build_pore_network(MeshFrame frame, const NetworkOptions& opt,
                               NetworkBuildTimes* times) {
  double margin = opt.image_margin;
  if (margin <= 0) {
    const double rmax =
        frame.radius.empty() ? 0.0 : *std::max_element(frame.radius.begin(), frame.radius.end());
    margin = 4.0 * rmax;
  }
  const double period = std::min(frame.cell_size.x(), frame.cell_size.z());
  const double box = layer_volume(frame);
  std::string why;
  // Each attempt after the first also makes the plate spheres 30 times flatter (see
  // triangulate_periodic): a fixed sequence, so that a rebuild stays deterministic.
  double plate_factor = kPlateSphereFactor;
  for (int attempt = 0; attempt < 5; ++attempt) {
    if (attempt > 0) {
      margin = std::min(1.5 * margin, period);
      plate_factor *= 30;
    }
    const auto t0 = std::chrono::steady_clock::now();
    PoreNetwork net;
    net.topology = triangulate_periodic(frame, margin, plate_factor);
    if (times) times->triangulation += seconds_since(t0);
    if (net.topology.unmatched_facets == 0) {
      const auto t1 = std::chrono::steady_clock::now();
      net.frame = frame;
      net.viscosity = opt.viscosity;
      build_throats(net);
      compute_geometry(net, opt);
      if (times) times->geometry += seconds_since(t1);
      double sum = 0;
      for (double v : net.region_volume)
        sum += v;
      // The real cells tile the layer exactly when the periodic mapping is right.
      if (std::abs(sum - box) <= 1e-8 * box) return net;
      why = "real cells fill " + std::to_string(sum / box) + " of the layer";
    } else {
      why =
          std::to_string(net.topology.unmatched_facets) + " facets without a periodic counterpart";
    }
  }
  // The last attempt's margin and plate radius.
  char last[120];
  std::snprintf(last, sizeof last, ", image margin %g m, plate spheres of %g x the extent)", margin,
                plate_factor);
  throw NumericalError("pfv: cannot build a periodic pore network (" + why + last);
}

} // namespace gouge::pfv
