// Macroscopic measures of the layer (SI section 2; docs/design.md §2.5).
// Porosity is given in three definitions, and every name says which.
#pragma once

#include "core/scene.hpp"

namespace gouge {

struct Observables {
  double normal_stress = 0; ///< Pa, σ_n on the top plate (total: sample + fluid)
  double shear_stress = 0;  ///< Pa, τ on the top plate
  double gap = 0;           ///< m, distance between the plate faces (layer thickness)
  double porosity_gap = 0;  ///< 1 − V_solid / (gap · Lx · Lz), all particles
  double porosity_band = 0; ///< porosity of the central band [y_b + e, y_t − e]
  /// 1 − V_free / (gap · Lx · Lz): only the particles not glued to a plate count as solid,
  /// although the glued ones lie inside the gap. The definition of the paper group's YADE
  /// scripts (the spheres not coloured as glued, over the volume between the plates).
  double porosity_free_particles = 0;
  double kinetic_energy = 0;       ///< J, translation + rotation of free particles
  double unbalanced_force = 0;     ///< mean |resultant| of free particles / mean |contact force|
  double slip = 0;                 ///< m, top plate x position
  double slip_velocity = 0;        ///< m/s, top plate x velocity
  std::int64_t contacts = 0;       ///< touching particle-particle contacts
  std::int64_t plate_contacts = 0; ///< touching particle-plate contacts
  std::int64_t sliding = 0;        ///< touching contacts (both kinds) with |F_t| >= F_n tan φ
  double coordination = 0;         ///< 2 · contacts / free particles
  double max_velocity = 0;         ///< m/s, fastest free particle
};

/// `band_exclusion` (m) is left out at each plate for porosity_band.
Observables measure(const Scene& scene, double tan_phi, double band_exclusion);

/// Solid volume of a sphere (centre y, radius r) inside the slab a <= y' <= b.
double sphere_slab_volume(double y, double r, double a, double b);

/// Throws NumericalError naming the step and the first particle with a non-finite
/// position or velocity, or a speed above max_speed (m/s).
void check_finite(const Scene& scene, double max_speed);

} // namespace gouge
