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
  const double dt = f * critical_time_step(p, E);
  // The checkpoint reader refuses non-positive radii and masses, so this holds for any state
  // read from a file; a zero or NaN step would freeze time and the run would never end.
  if (!(dt > 0) || !std::isfinite(dt))
    throw UserError(config_file + ": [time] step_factor " + std::to_string(f) +
                    " with [material] contact_modulus " + std::to_string(E) +
                    " gives a time step of " + std::to_string(dt) +
                    " s; it must be finite and > 0");
  return dt;
}

} // namespace gouge
