// Builds the PoreNetwork of a packing: triangulation (with enough periodic
// images that the real cells tile the layer), then the per-cell and per-throat
// geometry and the conductances.
#pragma once

#include "pfv/pore_network.hpp"

namespace gouge::pfv {

/// YADE's conductance clamp (FlowEngine's clampKValues, on by default there; off here:
/// docs/physics-notes.md, "YADE's conductance clamp"). After the conductances, the
/// reference globalK = L_mean sum V_pore / (sum S_solid 8 mu) over every throat of the
/// mesh (L the throat length, V_pore and S_solid the fluid volume and sphere surface
/// of its region, as in R_h = V_pore / S_solid), then every conductance into
/// [min_ratio, max_ratio] globalK; at every build, as YADE at every retriangulation.
struct ConductanceClamp {
  bool enabled = false;
  double min_ratio = 1e-4; ///< YADE's minKdivKmean
  double max_ratio = 100;  ///< YADE's maxKdivKmean
};

struct NetworkOptions {
  double viscosity = 1e-3;          ///< Pa s
  double min_fluid_fraction = 0.01; ///< floor of V_f / V_region and A_f / A
  double image_margin = 0;          ///< m; 0 = 2 largest diameters
  ConductanceClamp clamp = {};      ///< off: the published conductances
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
