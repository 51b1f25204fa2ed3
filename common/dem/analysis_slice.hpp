// The vertical slice of the analysis (SI §2.1): a slab normal to z, a number of
// mean particle diameters thick, periodic in z. Pure functions; no I/O.
#pragma once

#include "core/scene.hpp"

#include <cstddef>
#include <vector>

namespace gouge {

struct Slice {
  double center_z = 0;  ///< m, inside [0, Lz)
  double thickness = 0; ///< m, full thickness of the slab
};

/// Mean diameter of all particles (free and glued), m; 0 for an empty scene.
double mean_diameter(const Particles& particles);

/// The slab `thickness_diameters` mean diameters thick, centred at `center_z` (m), or at
/// the middle of the cell when center_z < 0.
Slice make_slice(const Scene& scene, double thickness_diameters, double center_z);

/// Signed periodic distance along z from the slice's centre plane, in [-Lz/2, Lz/2].
double slice_offset(const Slice& slice, double z, double cell_z);

/// True when the point lies in the slab, |offset| <= thickness / 2. A slab at least
/// as thick as the cell holds everything.
bool in_slice(const Slice& slice, double z, double cell_z);

/// Indices of the particles whose centre lies in the slab, in index order.
std::vector<std::size_t> particles_in_slice(const Scene& scene, const Slice& slice);

} // namespace gouge
