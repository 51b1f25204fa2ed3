#include "dem/plate_control.hpp"

#include <algorithm>

namespace gouge {

void NormalStressServo::before_integration(Scene& scene) {
  const double error =
      (top_plate_normal_stress(scene) - params_.target_stress) / params_.target_stress;
  scene.plates[kTop].velocity.y() =
      std::clamp(params_.gain * error, -params_.max_velocity, params_.max_velocity);
}

void ShearStressServo::before_integration(Scene& scene) {
  const double drive = (params_.target_stress - top_plate_shear_stress(scene)) * scene.cell.area();
  double& v = scene.plates[kTop].velocity.x();
  v = std::clamp(v + scene.clock.dt * drive / params_.plate_mass, -params_.max_velocity,
                 params_.max_velocity);
}

} // namespace gouge
