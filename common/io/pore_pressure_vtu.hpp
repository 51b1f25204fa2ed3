// VTK (.vtu) writer of the pore pressure field: one cell per pore, a
// tetrahedron between four sphere centres or a wedge from three sphere centres
// down to the plate, at the positions of the last remesh, with the cell data
// pressure (Pa), fluid_volume (m^3), porosity (V_f / V_cell) and plate
// (0 none, 1 bottom, 2 top). Written to a temporary file and renamed into place.
#pragma once

#include "pfv/pore_network.hpp"

#include <span>
#include <string>

namespace gouge {

/// Throws UserError when the file cannot be written. `pressure` has one value per cell.
void write_pore_pressure_vtu(const std::string& path, const pfv::PoreNetwork& network,
                             std::span<const double> pressure);

} // namespace gouge
