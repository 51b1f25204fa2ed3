// The DEM time step: Δt = f · min_i r_i sqrt(ρ/E) (the P-wave estimate YADE uses);
// f > 1 is refused unless forced, since the explicit scheme loses stability there.
#pragma once

#include "core/scene.hpp"

namespace gouge {

/// Critical estimate min_i r_i sqrt(m_i / (4/3 π r_i³) / E) in s (density from each mass).
double critical_time_step(const Particles& particles, double contact_modulus);

/// f · critical; throws UserError naming [time] step_factor when f > 1 and not allowed.
double choose_time_step(const Particles& particles, double contact_modulus, double step_factor,
                        bool allow_unstable, const std::string& config_file);

} // namespace gouge
