// Geometry of one pore cell and one throat (Chareyre et al. 2012; YADE
// FlowEngine's Network): power centres, fluid volumes, throat areas, hydraulic
// radii and conductances. Cells with a plate vertex are prisms between the
// facet of their three spheres and the plate plane; their power centre lies on
// the plate plane (the limit of an infinitely large plate sphere).
#pragma once

#include "pfv/cephes_atan.hpp"
#include "pfv/pore_network.hpp"

#include <array>

namespace gouge::pfv {

/// Throats shorter than this many mean facet radii are evaluated with this
/// length: coincident power centres (cospherical spheres, e.g. a cubic lattice)
/// would otherwise give an infinite conductance.
inline constexpr double kMinThroatLengthRatio = 0.1;

/// Vertex k of a cell's facet opposite vertex j.
inline constexpr int kFacetVertex[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};

/// atan2(y, x) for y >= 0, in [0, pi], to about 1 ulp: the angles of the pore
/// geometry are all of this kind, and it costs a third of the library's.
double upper_atan2(double y, double x);
/// Solid angle at a of the trihedral spanned by b - a, c - a, d - a (Van Oosterom & Strackee 1983).
double solid_angle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
/// Angle between two vectors, in [0, pi].
double angle_between(const Vec3& u, const Vec3& v);

/// Unit normal of plate k pointing into the sample.
inline Vec3 plate_inward(int plate) {
  return Vec3(0, plate == kBottom ? 1.0 : -1.0, 0);
}

struct CellVolume {
  double region = 0;        ///< tetrahedron, or prism between the spheres' facet and the plate, m^3
  double fluid = 0;         ///< region minus the sphere sectors r^3 Omega / 3, floored, m^3
  double signed_region = 0; ///< region with the tetrahedron's orientation sign, m^3
};

/// Volumes of a cell with its vertices where `frame` puts them.
CellVolume cell_volume(const MeshFrame& frame, const std::array<MeshVertex, 4>& cell,
                       double min_fluid_fraction);

/// Signed tetrahedron volume (sign = CGAL orientation) or prism volume: the
/// deformation measure of the remesh policy.
double region_volume(const MeshFrame& frame, const std::array<MeshVertex, 4>& cell);

/// Power centre: the point of equal power distance to the cell's spheres.
Vec3 power_centre(const MeshFrame& frame, const std::array<MeshVertex, 4>& cell);

/// Area of the plate face of a prism cell (0 for a cell without a plate vertex).
double plate_face_area(const MeshFrame& frame, const std::array<MeshVertex, 4>& cell);

struct ThroatGeometry {
  Vec3 normal = Vec3::Zero();  ///< unit, from the cell towards its neighbour
  double area = 0;             ///< facet area (triangle, or quad down to the plate), m^2
  double fluid_area = 0;       ///< area minus the sphere sections, floored, m^2
  double hydraulic_radius = 0; ///< pore volume / solid surface of the throat region, m
  double length = 0;           ///< distance between the power centres (floored), m
  double pore_volume = 0;      ///< fluid volume of the throat region (not floored), m^3
  double solid_surface = 0;    ///< sphere surface inside the throat region, m^2
  std::array<std::int32_t, 3> particle{-1, -1, -1}; ///< facet spheres, -1 for a plate
  std::array<double, 3> section{};                  ///< r^2 theta / 2 of each facet sphere, m^2
  std::array<double, 3> solid_share{}; ///< share of the throat's solid surface, sums to 1
};

/// Throat across the facet opposite vertex j of `cell`, between its power
/// centre and the neighbour's (already translated to the neighbour's image).
ThroatGeometry throat_geometry(const MeshFrame& frame, const std::array<MeshVertex, 4>& cell, int j,
                               const Vec3& centre, const Vec3& neighbour_centre,
                               double min_fluid_fraction);

/// Poiseuille conductance k = A_f R_h^2 / (2 mu L) (Chareyre 2012), m^3 / (Pa s).
inline double throat_conductance(const ThroatGeometry& t, double viscosity) {
  if (t.fluid_area <= 0 || t.length <= 0) return 0;
  return t.fluid_area * t.hydraulic_radius * t.hydraulic_radius / (2 * viscosity * t.length);
}

} // namespace gouge::pfv
