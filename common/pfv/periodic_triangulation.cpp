#include "pfv/periodic_triangulation.hpp"

#include "core/errors.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_3.h>
#include <CGAL/Regular_triangulation_cell_base_3.h>
#include <CGAL/Regular_triangulation_vertex_base_3.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <atomic>
#include <string>
#include <unordered_map>

namespace gouge::pfv {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase =
    CGAL::Triangulation_vertex_base_with_info_3<std::int32_t, Kernel,
                                                CGAL::Regular_triangulation_vertex_base_3<Kernel>>;
using CellBase = CGAL::Triangulation_cell_base_with_info_3<
    std::int32_t, Kernel,
    CGAL::Regular_triangulation_cell_base_3<Kernel, CGAL::Triangulation_cell_base_3<Kernel>,
                                            CGAL::Discard_hidden_points>>;
using Tds = CGAL::Triangulation_data_structure_3<VertexBase, CellBase>;
using Regular = CGAL::Regular_triangulation_3<Kernel, Tds>;
using WeightedPoint = Kernel::Weighted_point_3;
using CellHandle = Regular::Cell_handle;

/// A vertex as one integer; the order among the vertices of one particle is
/// the lexicographic order of the shifts, which translations preserve.
std::uint64_t encode(const MeshVertex& v) {
  return (static_cast<std::uint64_t>(v.particle + 2) << 24) |
         (static_cast<std::uint64_t>(v.sx + 2048) << 12) | static_cast<std::uint64_t>(v.sz + 2048);
}

/// The smallest particle vertex of a cell (every cell has at least two particle vertices).
MeshVertex min_particle_vertex(const std::array<MeshVertex, 4>& c) {
  const MeshVertex* best = nullptr;
  for (const MeshVertex& v : c)
    if (!v.is_plate() && (best == nullptr || encode(v) < encode(*best))) best = &v;
  return *best;
}

/// Key of the cell translated so that its smallest particle vertex is unshifted.
CellKey normalized_key(const std::array<MeshVertex, 4>& c, const MeshVertex& m) {
  CellKey k;
  for (int i = 0; i < 4; ++i) {
    MeshVertex v = c[i];
    if (!v.is_plate()) {
      v.sx = static_cast<std::int16_t>(v.sx - m.sx);
      v.sz = static_cast<std::int16_t>(v.sz - m.sz);
    }
    k[i] = encode(v);
  }
  std::sort(k.begin(), k.end());
  return k;
}

} // namespace

CellKey periodic_cell_key(const std::array<MeshVertex, 4>& cell) {
  return normalized_key(cell, min_particle_vertex(cell));
}

namespace {
std::atomic<std::int64_t> g_triangulations{0};
} // namespace

std::int64_t triangulations_built() {
  return g_triangulations.load();
}

PoreTopology triangulate_periodic(const MeshFrame& frame, double image_margin,
                                  double plate_sphere_factor) {
  ++g_triangulations;
  const double margin = std::min(image_margin, std::min(frame.cell_size.x(), frame.cell_size.z()));
  const std::size_t n = frame.position.size();
  const double lx = frame.cell_size.x(), lz = frame.cell_size.z();
  std::vector<MeshVertex> vertices;
  std::vector<std::pair<WeightedPoint, std::int32_t>> points;
  vertices.reserve(n * 3 / 2 + 2);
  points.reserve(n * 3 / 2 + 2);
  auto add = [&](MeshVertex v, const Vec3& x, double weight) {
    points.emplace_back(WeightedPoint(Kernel::Point_3(x.x(), x.y(), x.z()), weight),
                        static_cast<std::int32_t>(vertices.size()));
    vertices.push_back(v);
  };
  for (std::size_t p = 0; p < n; ++p) {
    const Vec3& x = frame.position[p];
    const double w = frame.radius[p] * frame.radius[p];
    std::array<std::int16_t, 3> xs{0, 0, 0}, zs{0, 0, 0};
    int nx = 1, nz = 1;
    if (x.x() < margin) xs[nx++] = 1;
    if (x.x() > lx - margin) xs[nx++] = -1;
    if (x.z() < margin) zs[nz++] = 1;
    if (x.z() > lz - margin) zs[nz++] = -1;
    for (int i = 0; i < nx; ++i)
      for (int k = 0; k < nz; ++k) {
        const MeshVertex v{static_cast<std::int32_t>(p), xs[i], zs[k]};
        add(v, x + frame.shift(v.sx, v.sz), w);
      }
  }
  const double extent = std::max({lx, lz, frame.plate_y[kTop] - frame.plate_y[kBottom]});
  const double big = plate_sphere_factor * extent;
  add(MeshVertex{kBottomPlateIndex, 0, 0}, Vec3(0.5 * lx, frame.plate_y[kBottom] - big, 0.5 * lz),
      big * big);
  add(MeshVertex{kTopPlateIndex, 0, 0}, Vec3(0.5 * lx, frame.plate_y[kTop] + big, 0.5 * lz),
      big * big);

  Regular rt(points.begin(), points.end());

  PoreTopology topo;
  topo.inserted_points = points.size();
  topo.image_margin = margin;
  {
    std::vector<char> seen(n, 0);
    for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v) {
      const MeshVertex& mv = vertices[v->info()];
      if (!mv.is_plate()) seen[mv.particle] = 1;
    }
    topo.hidden_particles = static_cast<std::size_t>(std::count(seen.begin(), seen.end(), 0));
  }

  auto cell_vertices = [&](CellHandle c) {
    std::array<MeshVertex, 4> cv;
    for (int i = 0; i < 4; ++i)
      cv[i] = vertices[c->vertex(i)->info()];
    return cv;
  };

  // Real cells: the member of each periodic family whose smallest particle vertex is unshifted.
  std::vector<CellHandle> real;
  std::unordered_map<CellKey, std::int32_t, CellKeyHash> index;
  index.reserve(rt.number_of_finite_cells());
  for (auto c = rt.finite_cells_begin(); c != rt.finite_cells_end(); ++c) {
    const auto cv = cell_vertices(c);
    const MeshVertex m = min_particle_vertex(cv);
    if (m.sx == 0 && m.sz == 0) {
      c->info() = static_cast<std::int32_t>(real.size());
      index.emplace(normalized_key(cv, m), c->info());
      real.push_back(c);
      topo.cells.push_back(cv);
    } else {
      c->info() = -1;
    }
  }
  for (auto c = rt.all_cells_begin(); c != rt.all_cells_end(); ++c)
    if (rt.is_infinite(c)) c->info() = -1;

  topo.neighbours.resize(real.size());
  for (std::size_t i = 0; i < real.size(); ++i) {
    for (int j = 0; j < 4; ++j) {
      const CellHandle nb = real[i]->neighbor(j);
      Neighbour& out_nb = topo.neighbours[i][j];
      if (rt.is_infinite(nb)) {
        ++topo.unmatched_facets;
        continue;
      }
      if (nb->info() >= 0) {
        out_nb = Neighbour{nb->info(), 0, 0};
        continue;
      }
      const auto cv = cell_vertices(nb);
      const MeshVertex m = min_particle_vertex(cv);
      const auto it = index.find(normalized_key(cv, m));
      if (it == index.end()) {
        ++topo.unmatched_facets;
        continue;
      }
      out_nb = Neighbour{it->second, m.sx, m.sz};
    }
  }
  return topo;
}

} // namespace gouge::pfv
