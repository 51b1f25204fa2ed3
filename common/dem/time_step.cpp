#include "dem/time_step.hpp"

#include "core/errors.hpp"

#include <cmath>
#include <limits>

namespace gouge {

double critical_time_step(const Particles& p, double E) {
  double dt = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius[i];
    const double density = p.mass[i] / (4.0 / 3.0 * M_PI * r * r * r);
    dt = std::min(dt, r * std::sqrt(density / E));
  }
  return dt;
}

double choose_time_step(const Particles& p, double E, double f, bool allow_unstable,
                        const std::string& config_file) {
  if (f > 1.0 && !allow_unstable)
    throw UserError(config_file + ": [time] step_factor: " + std::to_string(f) +
                    " is above the critical estimate; set [time] allow_unstable_step = true "
                    "to force it");
  if (p.size() == 0) throw UserError("the sample has no particles");
  return f * critical_time_step(p, E);
}

} // namespace gouge
