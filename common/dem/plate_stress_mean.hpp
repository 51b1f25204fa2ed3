// Means of σ_n and τ on the top plate over the steps between two time-series rows.
// Instantaneous plate stresses of a small layer fluctuate by a few percent from step to
// step (force chains forming and failing); the means are what a row reports. The sums
// live in the scene state, so a resumed run reports the same rows.
#pragma once

#include "core/restart_state.hpp"

namespace gouge {

class PlateStressMean {
public:
  explicit PlateStressMean(Scene& scene);
  /// Adds the current step's plate stresses.
  void accumulate(const Scene& scene);
  /// Mean σ_n and τ (Pa) since the last take(), then restarts; the current values
  /// when no step was accumulated.
  std::pair<double, double> take(const Scene& scene);

private:
  // In /plate_stress_mean: normal_stress_sum, shear_stress_sum (Pa), steps.
  double& normal_stress_sum_;
  double& shear_stress_sum_;
  double& steps_;
};

} // namespace gouge
