#include "dem/shear_relaxation.hpp"

#include "dem/plate_control.hpp"

#include <algorithm>
#include <cmath>

namespace gouge {

ShearRelaxation::ShearRelaxation(Scene& scene, ShearRelaxationCriteria criteria)
    : criteria_(criteria),
      shear_stress_sum_(state_value(scene, "inject", "relaxation_shear_stress_sum")),
      plate_velocity_sum_(state_value(scene, "inject", "relaxation_plate_velocity_sum")),
      steps_(state_value(scene, "inject", "relaxation_interval_steps")) {}

void ShearRelaxation::accumulate(const Scene& scene) {
  shear_stress_sum_ += top_plate_shear_stress(scene);
  plate_velocity_sum_ += scene.plates[kTop].velocity.x();
  steps_ += 1;
}

ShearRelaxationInterval ShearRelaxation::take() {
  ShearRelaxationInterval r;
  if (steps_ > 0) {
    r.mean_shear_stress = shear_stress_sum_ / steps_;
    r.mean_plate_velocity = plate_velocity_sum_ / steps_;
    const double target = criteria_.shear_stress_target;
    // A zero target (ratio 0) is measured against 1 Pa, as the servo does.
    r.relative_error = std::abs(r.mean_shear_stress - target) / std::max(std::abs(target), 1.0);
    r.settled = r.relative_error <= criteria_.tolerance &&
                std::abs(r.mean_plate_velocity) <= criteria_.plate_velocity;
  }
  shear_stress_sum_ = plate_velocity_sum_ = steps_ = 0;
  return r;
}

} // namespace gouge
