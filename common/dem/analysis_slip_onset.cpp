#include "dem/analysis_slip_onset.hpp"

#include <algorithm>
#include <cmath>

namespace gouge {

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Fills time and pore pressure where the velocity, taken at each row's end, crosses
/// `limit` between row r - 1 and row r: linear in log v when both are positive (creep
/// accelerates about exponentially), linear in v otherwise.
void locate(const InjectionRows& rows, std::size_t r, double limit, SlipOnset& o) {
  o.found = true;
  o.row = r;
  o.imposed_pressure = rows.imposed_pressure[r];
  if (r == 0) {
    o.time = rows.time[0];
    o.mean_pore_pressure = rows.mean_pore_pressure[0];
    return;
  }
  const double v0 = rows.slip_velocity[r - 1], v1 = rows.slip_velocity[r];
  double f = 1;
  if (v0 > 0 && limit > 0)
    f = std::log(limit / v0) / std::log(v1 / v0);
  else if (v1 > v0)
    f = (limit - v0) / (v1 - v0);
  f = std::clamp(f, 0.0, 1.0);
  o.time = rows.time[r - 1] + f * (rows.time[r] - rows.time[r - 1]);
  o.mean_pore_pressure = rows.mean_pore_pressure[r - 1] +
                         f * (rows.mean_pore_pressure[r] - rows.mean_pore_pressure[r - 1]);
}

bool armed(const InjectionRows& rows, std::size_t r) {
  return rows.imposed_pressure[r] > rows.imposed_pressure[0];
}

} // namespace

SlipOnset slip_at_threshold(const InjectionRows& rows, double velocity) {
  SlipOnset o;
  for (std::size_t r = 0; r < rows.time.size(); ++r)
    if (armed(rows, r) && rows.slip_velocity[r] > velocity) {
      locate(rows, r, velocity, o);
      break;
    }
  return o;
}

SlipOnset slip_onset(const InjectionRows& rows, double factor) {
  SlipOnset o;
  std::vector<double> level_means;
  double level_slip = 0, level_time = 0; // of the level in progress
  double level_pressure = NAN;
  for (std::size_t r = 1; r < rows.time.size(); ++r) {
    if (!armed(rows, r)) continue;
    if (rows.imposed_pressure[r] != level_pressure) { // a new level: the last one is complete
      if (level_time > 0) level_means.push_back(level_slip / level_time);
      level_slip = level_time = 0;
      level_pressure = rows.imposed_pressure[r];
    }
    if (!level_means.empty()) {
      const double creep = median(level_means);
      if (creep > 0 && rows.slip_velocity[r] > factor * creep) {
        locate(rows, r, factor * creep, o);
        o.creep_velocity = creep;
        return o;
      }
    }
    // A row's velocity is its mean over its interval: the level's slip is their sum.
    const double interval = rows.time[r] - rows.time[r - 1];
    level_slip += rows.slip_velocity[r] * interval;
    level_time += interval;
  }
  return o;
}

} // namespace gouge
