// Optional viscous shear force between neighbouring spheres (the third term of
// SI eq. 9; YADE FlowEngine's viscousShear): for each edge p-q of the pore
// mesh, the fluid between the two surfaces is sheared by their relative
// tangential velocity at the surfaces, over the area of the dual (power) face:
//   F_p = mu A dv_t / h,  h = max(surface gap, 0) + 0.45 mean radius,
// and -F_p on q, with the torques of these forces at the surfaces. Edges to
// the plates are left out (the plates are slip walls in the flow model).
#pragma once

#include "core/scene.hpp"
#include "pfv/pore_network.hpp"

#include <array>
#include <vector>

namespace gouge::pfv {

struct ShearEdges {
  std::vector<std::array<std::int32_t, 2>> particle; ///< p, q
  std::vector<std::array<std::int16_t, 2>> shift;    ///< q's image seen from p
  std::vector<double> area;                          ///< dual face area, m^2
  std::vector<std::int32_t> slot_offset;             ///< per particle, into slot
  std::vector<std::int32_t> slot;                    ///< 2 e + side
};

/// The sphere-sphere edges of the network with their dual face areas.
ShearEdges shear_edges(const PoreNetwork& net);

/// Adds the viscous shear forces and torques for the scene's current velocities.
void add_viscous_shear(const ShearEdges& edges, double viscosity, Scene& scene);

} // namespace gouge::pfv
