// Forces of the fluid on the solid (SI eq. 9; Chareyre et al. 2012).
//
// Each throat t between cells a and b (b seen at its image) carries, for each
// of its facet spheres i, the pressure on the sphere's section of the facet
// plane (area s_i) and the viscous drag of the flow through the throat, the
// pressure drop times the fluid area shared among the spheres by their solid
// surface in the throat (area d_i). Summing the two cells' pressures on a
// shared facet, the force on sphere i from throat t is
//   F_i = (P_a - P_b') (s_i + d_i) n_t,   n_t the unit normal from a to b,
// so a uniform pressure exerts no net force on any sphere, and the pressure
// part alone is the discrete form of the closed-surface integral of P n.
// The plates receive P_c times the plate face of each prism cell c.
#pragma once

#include "pfv/pore_network.hpp"

#include <array>
#include <span>

namespace gouge::pfv {

/// drop[t] = P_a - P_b' for every throat, with P_b' = P_b + G . (s_x L_x, 0, s_z L_z).
void throat_pressure_drops(const PoreNetwork& net, std::span<const double> pressure,
                           const Vec3& gradient, std::span<double> drop);

/// Fluid force on every particle (overwritten), gathered per particle in a fixed
/// order. The optional spans receive the pressure part and the viscous drag part.
void particle_fluid_forces(const PoreNetwork& net, std::span<const double> drop,
                           std::span<Vec3> force, std::span<Vec3> pressure_part = {},
                           std::span<Vec3> drag_part = {});

/// Force of the fluid on each plate (kBottom, kTop): it pushes the plate out of the sample.
std::array<Vec3, 2> plate_fluid_forces(const PoreNetwork& net, std::span<const double> pressure);

} // namespace gouge::pfv
