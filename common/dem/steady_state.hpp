// Steady-state test for drained shear: over the last `window` of shear strain, the
// friction coefficient and the porosity no longer trend (least-squares slope × window
// below a tolerance) and μ fluctuates within a band (standard deviation below a limit).
// Pure arithmetic on the sampled series; the shear stage feeds it its time series.
#pragma once

#include <vector>

namespace gouge {

struct SteadyStateParams {
  double min_strain = 0.3;                 ///< no steady state before this shear strain
  double window = 0.3;                     ///< shear strain of the window
  double friction_trend_tolerance = 0.02;  ///< |dμ/dγ| · window
  double porosity_trend_tolerance = 0.005; ///< |dn/dγ| · window
  double friction_band = 0.06;             ///< std of μ over the window
  int min_samples = 10;                    ///< samples the window must hold
};

struct SteadyStateResult {
  bool steady = false;
  double friction_mean = 0, porosity_mean = 0, shear_stress_mean = 0;
  double friction_std = 0;
  double friction_trend = 0, porosity_trend = 0; ///< slope × window
  int samples = 0;
};

/// strain, friction, porosity, shear_stress: one entry per sample, strain increasing.
SteadyStateResult test_steady_state(const std::vector<double>& strain,
                                    const std::vector<double>& friction,
                                    const std::vector<double>& porosity,
                                    const std::vector<double>& shear_stress,
                                    const SteadyStateParams& params);

} // namespace gouge
