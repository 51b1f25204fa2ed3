#include "pfv/viscous_shear.hpp"

#include "core/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace gouge::pfv {

namespace {
constexpr int kEdge[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
}

ShearEdges shear_edges(const PoreNetwork& net) {
  const MeshFrame& f = net.frame;
  // Per cell and edge: the piece of the dual face inside the cell, the
  // quadrilateral (radical point of the edge, facet power point, cell power
  // centre, other facet power point).
  struct Piece {
    std::int32_t p, q;
    std::int16_t sx, sz;
    double area;
  };
  std::vector<Piece> pieces;
  pieces.reserve(net.cell_count() * 6);
  for (std::size_t c = 0; c < net.cell_count(); ++c) {
    const auto& cell = net.topology.cells[c];
    const Vec3& centre = net.centre[c];
    for (const auto& e : kEdge) {
      const MeshVertex& u = cell[e[0]];
      const MeshVertex& v = cell[e[1]];
      if (u.is_plate() || v.is_plate()) continue;
      const Vec3 xu = f.vertex_position(u), xv = f.vertex_position(v);
      const double d = (xv - xu).norm();
      if (d <= 0) continue;
      const Vec3 t = (xv - xu) / d;
      const double ru = f.radius[u.particle], rv = f.radius[v.particle];
      const Vec3 radical = xu + (0.5 * (d * d + ru * ru - rv * rv) / d) * t;
      // The two facets of the cell that contain the edge are those opposite the other two vertices.
      std::array<Vec3, 2> q;
      int m = 0;
      for (int j = 0; j < 4; ++j) {
        if (j == e[0] || j == e[1]) continue;
        const MeshVertex& w = cell[6 - e[0] - e[1] - j]; // the facet opposite j is u, v, w
        // Facet plane through u, v and w (w a plate: the vertical plane through the edge).
        Vec3 normal = w.is_plate() ? t.cross(Vec3(0, 1, 0)) : t.cross(f.vertex_position(w) - xu);
        const double nn = normal.norm();
        q[m++] = nn > 0 ? centre - ((centre - xu).dot(normal / nn)) * (normal / nn) : centre;
      }
      const double area = 0.5 * std::abs((centre - radical).cross(q[1] - q[0]).dot(t));
      Piece piece{u.particle, v.particle, static_cast<std::int16_t>(v.sx - u.sx),
                  static_cast<std::int16_t>(v.sz - u.sz), area};
      if (piece.p > piece.q ||
          (piece.p == piece.q && (piece.sx < 0 || (piece.sx == 0 && piece.sz < 0)))) {
        std::swap(piece.p, piece.q);
        piece.sx = static_cast<std::int16_t>(-piece.sx);
        piece.sz = static_cast<std::int16_t>(-piece.sz);
      }
      pieces.push_back(piece);
    }
  }
  std::stable_sort(pieces.begin(), pieces.end(), [](const Piece& a, const Piece& b) {
    return std::tie(a.p, a.q, a.sx, a.sz) < std::tie(b.p, b.q, b.sx, b.sz);
  });
  ShearEdges out;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const Piece& pc = pieces[i];
    if (i > 0 &&
        std::tie(pc.p, pc.q, pc.sx, pc.sz) ==
            std::tie(pieces[i - 1].p, pieces[i - 1].q, pieces[i - 1].sx, pieces[i - 1].sz)) {
      out.area.back() += pc.area;
      continue;
    }
    out.particle.push_back({pc.p, pc.q});
    out.shift.push_back({pc.sx, pc.sz});
    out.area.push_back(pc.area);
  }
  const std::size_t np = f.position.size();
  out.slot_offset.assign(np + 1, 0);
  for (const auto& pq : out.particle) {
    ++out.slot_offset[pq[0] + 1];
    ++out.slot_offset[pq[1] + 1];
  }
  for (std::size_t p = 0; p < np; ++p)
    out.slot_offset[p + 1] += out.slot_offset[p];
  out.slot.assign(out.slot_offset[np], 0);
  std::vector<std::int32_t> fill(out.slot_offset.begin(), out.slot_offset.end() - 1);
  for (std::size_t e = 0; e < out.particle.size(); ++e)
    for (int side = 0; side < 2; ++side)
      out.slot[fill[out.particle[e][side]]++] = static_cast<std::int32_t>(2 * e + side);
  return out;
}

void add_viscous_shear(const ShearEdges& edges, double viscosity, Scene& scene) {
  const auto ne = static_cast<std::int64_t>(edges.particle.size());
  const auto& P = scene.particles;
  std::vector<Vec3> force(ne), torque_p(ne), torque_q(ne);
#pragma omp parallel for schedule(static) if (ne >= min_parallel_items())
  for (std::int64_t e = 0; e < ne; ++e) {
    const auto [p, q] = edges.particle[e];
    // Neighbours are far closer than half a period: the nearest image is the edge's.
    const Vec3 d = scene.cell.shortest(P.position[q] - P.position[p]);
    const double dist = d.norm();
    if (dist <= 0) {
      force[e] = torque_p[e] = torque_q[e] = Vec3::Zero();
      continue;
    }
    const Vec3 n = d / dist;
    const double rp = P.radius[p], rq = P.radius[q];
    const Vec3 arm_p = rp * n, arm_q = -rq * n;
    const Vec3 dv = (P.velocity[q] + P.angular_velocity[q].cross(arm_q)) -
                    (P.velocity[p] + P.angular_velocity[p].cross(arm_p));
    const Vec3 dv_t = dv - dv.dot(n) * n;
    const double h = std::max(dist - rp - rq, 0.0) + 0.45 * 0.5 * (rp + rq);
    force[e] = viscosity * edges.area[e] / h * dv_t; // on p; -force on q
    torque_p[e] = arm_p.cross(force[e]);
    torque_q[e] = arm_q.cross(-force[e]);
  }
  const auto np = static_cast<std::int64_t>(P.size());
#pragma omp parallel for schedule(static) if (np >= min_parallel_items())
  for (std::int64_t p = 0; p < np; ++p) {
    Vec3 f = Vec3::Zero(), t = Vec3::Zero();
    for (std::int32_t k = edges.slot_offset[p]; k < edges.slot_offset[p + 1]; ++k) {
      const std::int32_t e = edges.slot[k] / 2;
      if (edges.slot[k] % 2 == 0) {
        f += force[e];
        t += torque_p[e];
      } else {
        f -= force[e];
        t += torque_q[e];
      }
    }
    scene.particles.force[p] += f;
    scene.particles.torque[p] += t;
  }
}

} // namespace gouge::pfv
