// The one table that maps effect names (as scenes list them) to factories.
// An effect that a stage does not list is never constructed.
#pragma once

#include "config/scene_config.hpp"
#include "effects/effect.hpp"

#include <memory>
#include <string>
#include <vector>

namespace gouge {

/// What a factory may read: the whole config plus the values the stage decides.
struct EffectContext {
  const SceneConfig& config;
  const Scene& scene;
  double friction_angle_rad = 0; ///< rad, this stage's contact friction
  double damping = 0;            ///< Cundall λ of this stage
  double normal_stress = 0;      ///< Pa, σ_n target of the vertical servo
  double shear_velocity = 0;     ///< m/s, plate_drive
  double shear_stress = 0;       ///< Pa, shear_stress_servo target
};

struct EffectEntry {
  const char* name;
  const char* summary;
  std::unique_ptr<Effect> (*make)(const EffectContext&);
};

const std::vector<EffectEntry>& effect_registry();

/// Builds the listed effects in list order. `key` names the config key for errors
/// ("[compact] effects"). Unknown or repeated names: UserError.
std::vector<std::unique_ptr<Effect>> build_effects(const std::vector<std::string>& names,
                                                   const EffectContext& context,
                                                   const std::string& key);

/// How many effects of this name build_effects has constructed in this process.
std::int64_t effect_constructions(const std::string& name);

} // namespace gouge
