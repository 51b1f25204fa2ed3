// An effect is one piece of physics or control that a scene lists by name
// (DESIGN.md §3). It declares the points of the step it needs; the step loop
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
  virtual void before_integration(Scene&) {}
  virtual void after_integration(Scene&) {}
  /// Writes what the effect needs to continue bit-identically into scene.state
  /// (called before every checkpoint write). Stateless effects keep the default.
  virtual void save_state(Scene&) const {}
};

} // namespace gouge
