// Builds the PoreNetwork of a packing: triangulation (with enough periodic
// images that the real cells tile the layer), then the per-cell and per-throat
// geometry and the conductances.
#pragma once

#include "pfv/pore_network.hpp"

namespace gouge::pfv {

struct NetworkOptions {
  double viscosity = 1e-3;          ///< Pa s
  double min_fluid_fraction = 0.01; ///< floor of V_f / V_region and A_f / A
  double image_margin = 0;          ///< m; 0 = 2 largest diameters
};

struct NetworkBuildTimes {
  double triangulation = 0; ///< s
  double geometry = 0;      ///< s
};

/// Throws NumericalError when no image margin up to half a period gives real
/// cells that tile the layer between the plates.
PoreNetwork build_pore_network(MeshFrame frame, const NetworkOptions& options,
                               NetworkBuildTimes* times = nullptr);

/// Volume of the layer between the plates over one period, m^3.
inline double layer_volume(const MeshFrame& f) {
  return f.cell_size.x() * f.cell_size.z() * (f.plate_y[kTop] - f.plate_y[kBottom]);
}

} // namespace gouge::pfv
