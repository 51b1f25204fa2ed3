// Steady-state test for drained shear: over the last `window` of shear strain, the
// friction coefficient and the porosity no longer trend (least-squares slope × window
// below a tolerance) and μ fluctuates within a band (standard deviation below a limit).
// Pure arithmetic on the sampled series; the shear stage feeds it its time series.
//
// Where to stop (SteadyStop): the trend test passes when the window's slope crosses the
// tolerance, and after a peak that slope comes up from below, so a rising last row pushes
// it through. Stopped on the first steady row, sheared layers end on a strong swing (11 of
// 13 runs, +0.6 standard deviations on average), and an injection from there starts from a
// stronger state than the mean (docs/validation.md, the steady-state stop). SteadyStop
// shears on from the first steady row to the first row whose friction lies within
// `stop_band` standard deviations of its window's mean.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace gouge {

struct SteadyStateParams {
  double min_strain = 0.3;                 ///< no steady state before this shear strain
  double window = 0.3;                     ///< shear strain of the window
  double friction_trend_tolerance = 0.02;  ///< |dμ/dγ| · window
  double porosity_trend_tolerance = 0.005; ///< |dn/dγ| · window
  double friction_band = 0.06;             ///< std of μ over the window
  int min_samples = 10;                    ///< samples the window must hold
  double stop_band = 0.25; ///< |μ_last − μ_mean| / std at the stop; 0: the first steady row
};

struct SteadyStateResult {
  bool steady = false;
  double friction_mean = 0, porosity_mean = 0, shear_stress_mean = 0;
  double friction_std = 0;
  double friction_trend = 0, porosity_trend = 0; ///< slope × window
  double last_friction_deviation = 0;            ///< (μ of the last sample − mean) / std
  int samples = 0;
};

/// strain, friction, porosity, shear_stress: one entry per sample, strain increasing;
/// the record's first `rows` samples (all by default) are tested.
SteadyStateResult test_steady_state(const std::vector<double>& strain,
                                    const std::vector<double>& friction,
                                    const std::vector<double>& porosity,
                                    const std::vector<double>& shear_stress,
                                    const SteadyStateParams& params,
                                    std::size_t rows = std::numeric_limits<std::size_t>::max());

/// The stop of a drained shear over its growing record. The first steady row marks the
/// steady state. The stop is then the first row, from that one on, whose friction lies
/// within stop_band standard deviations of its window's mean (that window need not pass
/// the trend test again: a small layer's trend hovers about the tolerance), or, if none
/// comes, the row one window of strain past the first steady row (band_missed). With
/// stop_band 0 the stop is the first steady row.
class SteadyStop {
public:
  explicit SteadyStop(const SteadyStateParams& params) : p_(params) {}

  /// Reads the rows not seen yet (after a resume all of them, so that it finds the same
  /// first steady row again); true when the record's last row is the stop.
  bool update(const std::vector<double>& strain, const std::vector<double>& friction,
              const std::vector<double>& porosity, const std::vector<double>& shear_stress);

  bool steady_found() const { return !std::isnan(first_steady_strain_); }
  double first_steady_strain() const { return first_steady_strain_; } ///< NaN before
  bool band_missed() const { return band_missed_; }

private:
  SteadyStateParams p_;
  std::size_t seen_ = 0;
  double first_steady_strain_ = std::numeric_limits<double>::quiet_NaN();
  bool stop_ = false, band_missed_ = false;
};

} // namespace gouge
