#include "dem/shear_relaxation.hpp"

#include "dem/plate_control.hpp"

#include <algorithm>
#include <cmath>

namespace gouge {

ShearRelaxation::ShearRelaxation(Scene& scene, ShearRelaxationCriteria criteria)
    : criteria_(criteria), sums_(scene.state["inject"]["relaxation_sums"].real) {
  if (sums_.size() != 3) sums_.assign(3, 0.0);
}

void ShearRelaxation::accumulate(const Scene& scene) {
  sums_[0] += top_plate_shear_stress(scene);
  sums_[1] += scene.plates[kTop].velocity.x();
  sums_[2] += 1;
}

ShearRelaxationInterval ShearRelaxation::take() {
  ShearRelaxationInterval r;
  if (sums_[2] > 0) {
    r.mean_shear_stress = sums_[0] / sums_[2];
    r.mean_plate_velocity = sums_[1] / sums_[2];
    const double target = criteria_.shear_stress_target;
    // A zero target (ratio 0) is measured against 1 Pa, as the servo does.
    r.relative_error = std::abs(r.mean_shear_stress - target) / std::max(std::abs(target), 1.0);
    r.settled = r.relative_error <= criteria_.tolerance &&
                std::abs(r.mean_plate_velocity) <= criteria_.plate_velocity;
  }
  sums_.assign(3, 0.0);
  return r;
}

} // namespace gouge
