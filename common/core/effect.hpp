// An effect is one piece of physics or control that a scene lists by name
// (docs/design.md §3.2). It declares the points of the step it needs; the step loop
// calls only those (as LAMMPS fixes declare setmask()).
#pragma once

#include "core/scene.hpp"

#include <string_view>

namespace gouge {

/// Points of one step, in the order the step loop visits them.
enum Hook : unsigned {
  kBeforeForces = 1u << 0,      ///< neighbour lists, pore-mesh updates
  kForces = 1u << 1,            ///< add to particle forces/torques and plate forces
  kBeforeIntegration = 1u << 2, ///< boundary control (servos) and damping, forces complete
  kAfterIntegration = 1u << 3,  ///< bookkeeping on the new positions
};

class Effect {
public:
  virtual ~Effect() = default;
  virtual std::string_view name() const = 0;
  /// Bitwise OR of Hook values.
  virtual unsigned hooks() const = 0;
  virtual void before_forces(Scene&) {}
  virtual void add_forces(Scene&) {}
  /// add_forces for the first effect at the forces point, on particle forces and torques
  /// not yet zeroed this step: by default zero_particle_forces, then add_forces. An effect
  /// that overwrites every particle's force and torque with exactly the bits it would have
  /// added to zero may override it and save that pass over the particles.
  virtual void set_forces(Scene& scene);
  virtual void before_integration(Scene&) {}
  virtual void after_integration(Scene&) {}
  /// Writes what the effect needs to continue bit-identically into scene.state
  /// (called before every checkpoint write). Stateless effects keep the default.
  virtual void save_state(Scene&) const {}
};

/// Every particle's force and torque set to zero (in parallel for a large scene).
void zero_particle_forces(Scene& scene);

} // namespace gouge
