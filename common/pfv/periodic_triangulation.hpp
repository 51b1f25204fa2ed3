// The pore partition: the regular (weighted Delaunay) triangulation of the
// sphere centres with weights r^2 (CGAL Regular_triangulation_3, exact
// predicates, range insertion with spatial sorting). Periodic in x and z by
// inserting images of the spheres near the faces; every periodic family of
// cells is kept once (its "real" member) and the others (ghosts) are mapped to
// it. The plates are two huge spheres whose surfaces are the plate planes
// (as YADE's FlowEngine does), so the cells along a plate have it as a vertex.
#pragma once

#include "pfv/pore_network.hpp"

#include <array>
#include <cstdint>

namespace gouge::pfv {

/// Radius of a plate sphere in units of the largest extent of the sample: its
/// surface departs from the plate plane by s^2 / (2 R) at a lateral distance s,
/// below 1e-4 of the extent over the images.
inline constexpr double kPlateSphereFactor = 1e4;

/// Triangulates the spheres of `frame` (positions in [0, L) along x and z, or
/// close to it). Images are inserted for spheres within `image_margin` (at most
/// one period) of a periodic face. A real cell's facet whose neighbour has no
/// real counterpart is counted in PoreTopology::unmatched_facets. Either the margin
/// is too small for the local cell size, or a plate cell was decided one way in a
/// real cell and the other way in its image. A plate sphere is not periodic: its
/// surface's slope changes by L / R over a period L, so the two copies of a seam see
/// the plate tilted by L / R against each other (1e-4 rad with the default factor). A
/// group of glued particles that close to co-spherical with the plate stays so for as
/// long as the layer creeps. The caller retries with a larger margin and a larger
/// `plate_sphere_factor` (flatter plates: R = factor x the sample's extent).
PoreTopology triangulate_periodic(const MeshFrame& frame, double image_margin,
                                  double plate_sphere_factor = kPlateSphereFactor);

/// How many triangulations this process has built (a dry scene must build none).
std::int64_t triangulations_built();

/// Identifies a cell up to a periodic translation: its vertices, translated so
/// that the smallest particle vertex is unshifted, as sorted integers.
using CellKey = std::array<std::uint64_t, 4>;
CellKey periodic_cell_key(const std::array<MeshVertex, 4>& cell);
struct CellKeyHash {
  std::size_t operator()(const CellKey& k) const {
    std::uint64_t h = 1469598103934665603ull;
    for (std::uint64_t x : k)
      h = (h ^ x) * 1099511628211ull;
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

} // namespace gouge::pfv
