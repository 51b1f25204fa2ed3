// The DEM time step: Δt = f · min_i r_i sqrt(ρ/E) (the P-wave estimate YADE uses);
// f > 1 is refused unless forced, since the explicit scheme loses stability there.
#pragma once

#include "config/keys.hpp"
#include "core/scene.hpp"

namespace gouge {

struct TimeParams { // [time]
  double step_factor = 0.5;
  bool allow_unstable_step = false;
  double max_overlap_ratio = 0.2;
};

inline void declare_keys(Keys& k, TimeParams& p) {
  k.number("step_factor", p.step_factor, "–", Range::positive(), "f in Δt = f · min r sqrt(ρ/E)");
  k.boolean("allow_unstable_step", p.allow_unstable_step,
            "accept f > 1 (above the critical estimate), refused otherwise");
  k.number("max_overlap_ratio", p.max_overlap_ratio, "–", Range::positive(),
           "an input overlap above this times the smaller radius is refused");
  k.check(p.step_factor <= 1.0 || p.allow_unstable_step, "step_factor",
          "is above the critical estimate (1.0); set [time] allow_unstable_step = true to force it",
          "above 1.0 only with allow_unstable_step = true");
}

/// Critical estimate min_i r_i sqrt(m_i / (4/3 π r_i³) / E) in s (density from each mass).
double critical_time_step(const Particles& particles, double contact_modulus);

/// f · critical; throws UserError naming [time] step_factor when f > 1 and not allowed.
double choose_time_step(const Particles& particles, double contact_modulus, double step_factor,
                        bool allow_unstable, const std::string& config_file);

} // namespace gouge
