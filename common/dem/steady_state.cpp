#include "dem/steady_state.hpp"

#include <algorithm>
#include <cmath>

namespace gouge {

namespace {
/// Least-squares slope of y against x over [first, n).
double slope(const std::vector<double>& x, const std::vector<double>& y, std::size_t first,
             std::size_t n) {
  double mx = 0, my = 0;
  for (std::size_t k = first; k < n; ++k) {
    mx += x[k];
    my += y[k];
  }
  const double m = static_cast<double>(n - first);
  mx /= m;
  my /= m;
  double sxy = 0, sxx = 0;
  for (std::size_t k = first; k < n; ++k) {
    sxy += (x[k] - mx) * (y[k] - my);
    sxx += (x[k] - mx) * (x[k] - mx);
  }
  return sxx > 0 ? sxy / sxx : 0;
}

double mean(const std::vector<double>& y, std::size_t first, std::size_t n) {
  double s = 0;
  for (std::size_t k = first; k < n; ++k)
    s += y[k];
  return s / static_cast<double>(n - first);
}
} // namespace

SteadyStateResult test_steady_state(const std::vector<double>& strain,
                                    const std::vector<double>& friction,
                                    const std::vector<double>& porosity,
                                    const std::vector<double>& shear_stress,
                                    const SteadyStateParams& p, std::size_t rows) {
  SteadyStateResult r;
  const std::size_t n = std::min(rows, strain.size());
  if (n < 2 || strain[n - 1] < p.min_strain) return r;
  const double start = strain[n - 1] - p.window;
  if (strain.front() > start) return r; // the window is not covered yet
  std::size_t first = n;
  while (first > 0 && strain[first - 1] >= start)
    --first;
  r.samples = static_cast<int>(n - first);
  if (r.samples < p.min_samples) return r;
  r.friction_mean = mean(friction, first, n);
  r.porosity_mean = mean(porosity, first, n);
  r.shear_stress_mean = mean(shear_stress, first, n);
  double var = 0;
  for (std::size_t k = first; k < n; ++k)
    var += (friction[k] - r.friction_mean) * (friction[k] - r.friction_mean);
  r.friction_std = std::sqrt(var / r.samples);
  r.friction_trend = slope(strain, friction, first, n) * p.window;
  r.porosity_trend = slope(strain, porosity, first, n) * p.window;
  r.steady = std::abs(r.friction_trend) < p.friction_trend_tolerance &&
             std::abs(r.porosity_trend) < p.porosity_trend_tolerance &&
             r.friction_std < p.friction_band;
  r.last_friction_deviation =
      r.friction_std > 0 ? (friction[n - 1] - r.friction_mean) / r.friction_std : 0;
  return r;
}

bool SteadyStop::update(const std::vector<double>& strain, const std::vector<double>& friction,
                        const std::vector<double>& porosity,
                        const std::vector<double>& shear_stress) {
  for (std::size_t rows = seen_ + 1; rows <= strain.size() && !stop_; ++rows) {
    const SteadyStateResult r =
        test_steady_state(strain, friction, porosity, shear_stress, p_, rows);
    if (!steady_found()) {
      if (!r.steady) continue;
      first_steady_strain_ = strain[rows - 1];
    }
    if (p_.stop_band <= 0 || (r.samples > 0 && std::abs(r.last_friction_deviation) <= p_.stop_band))
      stop_ = true;
    else if (strain[rows - 1] - first_steady_strain_ >= p_.window)
      stop_ = band_missed_ = true;
  }
  seen_ = strain.size();
  return stop_;
}

} // namespace gouge
