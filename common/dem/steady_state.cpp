#include "dem/steady_state.hpp"

#include <cmath>

namespace gouge {

namespace {
/// Least-squares slope of y against x over [first, n).
double slope(const std::vector<double>& x, const std::vector<double>& y, std::size_t first) {
  const std::size_t n = x.size();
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

double mean(const std::vector<double>& y, std::size_t first) {
  double s = 0;
  for (std::size_t k = first; k < y.size(); ++k)
    s += y[k];
  return s / static_cast<double>(y.size() - first);
}
} // namespace

SteadyStateResult test_steady_state(const std::vector<double>& strain,
                                    const std::vector<double>& friction,
                                    const std::vector<double>& porosity,
                                    const std::vector<double>& shear_stress,
                                    const SteadyStateParams& p) {
  SteadyStateResult r;
  const std::size_t n = strain.size();
  if (n < 2 || strain.back() < p.min_strain) return r;
  const double start = strain.back() - p.window;
  if (strain.front() > start) return r; // the window is not covered yet
  std::size_t first = n;
  while (first > 0 && strain[first - 1] >= start)
    --first;
  r.samples = static_cast<int>(n - first);
  if (r.samples < p.min_samples) return r;
  r.friction_mean = mean(friction, first);
  r.porosity_mean = mean(porosity, first);
  r.shear_stress_mean = mean(shear_stress, first);
  double var = 0;
  for (std::size_t k = first; k < n; ++k)
    var += (friction[k] - r.friction_mean) * (friction[k] - r.friction_mean);
  r.friction_std = std::sqrt(var / r.samples);
  r.friction_trend = slope(strain, friction, first) * p.window;
  r.porosity_trend = slope(strain, porosity, first) * p.window;
  r.steady = std::abs(r.friction_trend) < p.friction_trend_tolerance &&
             std::abs(r.porosity_trend) < p.porosity_trend_tolerance &&
             r.friction_std < p.friction_band;
  return r;
}

} // namespace gouge
