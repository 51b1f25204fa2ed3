#include "dem/plate_control.hpp"

#include <algorithm>

namespace gouge {

void NormalStressServo::before_integration(Scene& scene) {
  const double error =
      (top_plate_normal_stress(scene) - params_.target_stress) / params_.target_stress;
  scene.plates[kTop].velocity.y() =
      std::clamp(params_.gain * error, -params_.max_velocity, params_.max_velocity);
}

ShearStressServo::ShearStressServo(ShearStressControlParams p, const Scene& scene) : params_(p) {
  const auto g = scene.state.find("shear_stress_servo");
  if (g != scene.state.end()) {
    const auto a = g->second.find("integral_velocity");
    if (a != g->second.end() && a->second.real.size() == 1) integral_velocity_ = a->second.real[0];
  }
  // A fresh start begins with no integral: the proportional part alone first brings the
  // layer to the target stress.
}

void ShearStressServo::before_integration(Scene& scene) {
  const double e = (params_.target_stress - top_plate_shear_stress(scene)) /
                   std::max(std::abs(params_.target_stress), 1.0);
  const double cap = params_.max_velocity;
  integral_velocity_ = std::clamp(
      integral_velocity_ + params_.gain * e * scene.clock.dt / params_.integral_time, -cap, cap);
  scene.plates[kTop].velocity.x() = std::clamp(params_.gain * e + integral_velocity_, -cap, cap);
}

void ShearStressServo::save_state(Scene& scene) const {
  scene.state["shear_stress_servo"]["integral_velocity"].real = {integral_velocity_};
}

} // namespace gouge
