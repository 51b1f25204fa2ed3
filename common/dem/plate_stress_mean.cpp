#include "dem/plate_stress_mean.hpp"

#include "dem/plate_control.hpp"

namespace gouge {

PlateStressMean::PlateStressMean(Scene& scene)
    : sums_(scene.state["plate_stress_mean"]["sums"].real) {
  if (sums_.size() != 3) sums_.assign(3, 0.0);
}

void PlateStressMean::accumulate(const Scene& scene) {
  sums_[0] += top_plate_normal_stress(scene);
  sums_[1] += top_plate_shear_stress(scene);
  sums_[2] += 1;
}

std::pair<double, double> PlateStressMean::take(const Scene& scene) {
  std::pair<double, double> m{top_plate_normal_stress(scene), top_plate_shear_stress(scene)};
  if (sums_[2] > 0) m = {sums_[0] / sums_[2], sums_[1] / sums_[2]};
  sums_.assign(3, 0.0);
  return m;
}

} // namespace gouge
