#include "dem/plate_control.hpp"

#include <algorithm>
#include <cmath>

namespace gouge {

namespace {

/// The integral velocity a servo saved under scene.state[group], or 0 (a fresh start: the
/// proportional part alone first brings the layer to the target stress).
double saved_integral_velocity(const Scene& scene, const char* group) {
  const auto g = scene.state.find(group);
  if (g == scene.state.end()) return 0;
  const auto a = g->second.find("integral_velocity");
  return a != g->second.end() && a->second.real.size() == 1 ? a->second.real[0] : 0;
}

} // namespace

NormalStressServo::NormalStressServo(NormalStressServoParams p, const Scene& scene)
    : params_(p), error_scale_(p.target_stress),
      integral_velocity_(p.integral_time > 0 ? saved_integral_velocity(scene, "plate_servo") : 0) {}

void NormalStressServo::before_integration(Scene& scene) {
  const double error = (top_plate_normal_stress(scene) - params_.target_stress) / error_scale_;
  const double cap = params_.max_velocity;
  // No integration while the output is at its cap (a compaction's approach, a rupture):
  // an integral wound up there would drive the plate on long after the stress is reached.
  if (params_.integral_time > 0 && std::abs(params_.gain * error + integral_velocity_) < cap)
    integral_velocity_ = std::clamp(integral_velocity_ + params_.gain * error * scene.clock.dt /
                                                             params_.integral_time,
                                    -cap, cap);
  scene.plates[kTop].velocity.y() =
      std::clamp(params_.gain * error + integral_velocity_, -cap, cap);
}

void NormalStressServo::save_state(Scene& scene) const {
  if (params_.integral_time > 0)
    scene.state["plate_servo"]["integral_velocity"].real = {integral_velocity_};
}

ShearStressServo::ShearStressServo(ShearStressControlParams p, const Scene& scene)
    : params_(p), integral_velocity_(saved_integral_velocity(scene, "shear_stress_servo")) {}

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
