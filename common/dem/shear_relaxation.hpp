// The end of the shear-stress relaxation that precedes an injection's pressure steps
// (issue 25, item 3). From the sheared steady state the shear-stress servo brings τ from
// τ_ss down to the test's target; the pressure steps start only once the layer holds the
// target at rest. The authors' group relaxes with damping 0.3 until the unbalanced force
// and |τ - τ_target| / τ_target are both below 1e-3, checked every 100 steps
// (Larkem2110/cyclic-injection-yade-forcechains, scripts/02_cyclic_injection.py); here
// the same test is made on means over each check interval (an instantaneous plate stress
// of a small layer moves by a few percent from step to step):
//   |<τ> - τ_target| <= tolerance · τ_target   and   |<v_x>| <= plate_velocity,
// with <v_x> the top plate's mean x velocity over the interval, the "nearly at rest" of
// the protocol (the plate is the layer's one free boundary along x). The sums live in the
// scene state, so a resumed run ends the relaxation at the same step. No I/O.
#pragma once

#include "core/restart_state.hpp"

namespace gouge {

struct ShearRelaxationCriteria {
  double shear_stress_target = 0; ///< Pa, τ_target
  double tolerance = 1e-3;        ///< relative error of the interval-mean τ
  double plate_velocity = 1e-4;   ///< m/s, bound on the interval-mean plate x velocity
};

struct ShearRelaxationInterval {
  double mean_shear_stress = 0;   ///< Pa
  double mean_plate_velocity = 0; ///< m/s
  double relative_error = 0;      ///< |<τ> - τ_target| / τ_target
  bool settled = false;           ///< both criteria met over the interval
};

class ShearRelaxation {
public:
  /// Sums kept in /inject: relaxation_shear_stress_sum (Pa), relaxation_plate_velocity_sum
  /// (m/s), relaxation_interval_steps.
  ShearRelaxation(Scene& scene, ShearRelaxationCriteria criteria);
  /// Adds the current step's top-plate shear stress and x velocity.
  void accumulate(const Scene& scene);
  /// The interval since the last take() against the criteria; restarts the sums.
  ShearRelaxationInterval take();

private:
  ShearRelaxationCriteria criteria_;
  double& shear_stress_sum_;
  double& plate_velocity_sum_;
  double& steps_;
};

} // namespace gouge
