#include "dem/plate_stress_mean.hpp"

#include "dem/plate_control.hpp"

namespace gouge {

PlateStressMean::PlateStressMean(Scene& scene)
    : normal_stress_sum_(state_value(scene, "plate_stress_mean", "normal_stress_sum")),
      shear_stress_sum_(state_value(scene, "plate_stress_mean", "shear_stress_sum")),
      steps_(state_value(scene, "plate_stress_mean", "steps")) {}

void PlateStressMean::accumulate(const Scene& scene) {
  normal_stress_sum_ += top_plate_normal_stress(scene);
  shear_stress_sum_ += top_plate_shear_stress(scene);
  steps_ += 1;
}

std::pair<double, double> PlateStressMean::take(const Scene& scene) {
  std::pair<double, double> m{top_plate_normal_stress(scene), top_plate_shear_stress(scene)};
  if (steps_ > 0) m = {normal_stress_sum_ / steps_, shear_stress_sum_ / steps_};
  normal_stress_sum_ = shear_stress_sum_ = steps_ = 0;
  return m;
}

} // namespace gouge
