// Permeability of a packing from steady Darcy flow through its pore network
// (Chareyre et al. 2012): k = Q mu L / (A dP).
//  - k_y: pressure difference between the plates (cells touching each plate
//    imposed), Q the flow through the layer, L the gap, A = L_x L_z;
//  - k_x, k_z: a macroscopic gradient G across the periodic directions with
//    impervious plates, Q the flow through one period's cross-section
//    (A = gap L_z or gap L_x), dP / L = |G|. The same flow counted only
//    through the central half of the gap gives the core permeabilities, free
//    of the looser layers along the plates.
#pragma once

#include "core/scene.hpp"
#include "pfv/pore_network.hpp"

namespace gouge::pfv {

struct PermeabilityResult {
  double kx = 0, ky = 0, kz = 0;   ///< m^2
  double kx_core = 0, kz_core = 0; ///< m^2, flow through the central half of the gap only
  double inflow = 0;               ///< m^3/s into the layer at the bottom (k_y problem)
  double outflow = 0;              ///< m^3/s out at the top (k_y problem)
  double porosity = 0;             ///< 1 - V_solid / (gap L_x L_z)
  double fluid_porosity = 0;       ///< sum V_f / sum V_region of the pore cells
  std::size_t cells = 0;
  std::size_t throats = 0;
};

/// Measures the diagonal of the permeability tensor of `network` (its
/// conductances were computed for network.viscosity; k does not depend on it).
PermeabilityResult measure_permeability(const PoreNetwork& network);

} // namespace gouge::pfv
