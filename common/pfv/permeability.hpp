// Permeability of a packing from steady Darcy flow through its pore network
// (Chareyre et al. 2012): k = Q mu L / (A dP).
//  - k_y: pressure difference between the plates (cells touching each plate
//    imposed), Q the flow through the layer, L the gap, A = L_x L_z;
//  - k_x, k_z: a macroscopic gradient G across the periodic directions with
//    impervious plates, Q the flow through one period's cross-section
//    (A = gap L_z or gap L_x), dP / L = |G|. The same flow counted only
//    through the central half of the gap gives the core permeabilities, free
//    of the layers along the plates.
// Optionally a profile across the gap in equal slabs: k_x, k_z from the flow
// through each slab's part of the section (their mean is k_x, k_z exactly), k_y
// from each slab's own pressure gradient in the k_y problem (the slabs are in
// series: their harmonic mean is about k_y). A layered packing is anisotropic
// even where each slab is not: k_x averages the slabs, k_y is ruled by the
// tightest ones.
#pragma once

#include "core/scene.hpp"
#include "pfv/pore_network.hpp"

#include <vector>

namespace gouge::pfv {

/// One slab of the profile: y_low <= (pore cell centre or throat midpoint).y < y_high.
struct PermeabilitySlab {
  double y_low = 0, y_high = 0;  ///< m
  double porosity = 0;           ///< sum V_f / sum V_region of the slab's pore cells
  double kx = 0, ky = 0, kz = 0; ///< m^2; ky is NaN where the slab has too few free cells
  std::size_t cells = 0;         ///< pore cells whose centre is in the slab
};

struct PermeabilityResult {
  double kx = 0, ky = 0, kz = 0;   ///< m^2
  double kx_core = 0, kz_core = 0; ///< m^2, flow through the central half of the gap only
  double inflow = 0;               ///< m^3/s into the layer at the bottom (k_y problem)
  double outflow = 0;              ///< m^3/s out at the top (k_y problem)
  double porosity = 0;             ///< 1 - V_solid / (gap L_x L_z)
  double fluid_porosity = 0;       ///< sum V_f / sum V_region of the pore cells
  std::size_t cells = 0;
  std::size_t throats = 0;
  std::vector<PermeabilitySlab> profile; ///< bottom to top; empty unless asked for
};

/// Measures the diagonal of the permeability tensor of `network` (its
/// conductances were computed for network.viscosity; k does not depend on it),
/// and its profile in `slabs` equal slabs of the gap when slabs > 0.
PermeabilityResult measure_permeability(const PoreNetwork& network, int slabs = 0);

} // namespace gouge::pfv
