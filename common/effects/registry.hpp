// The one table that maps effect names (as scenes list them) to factories.
// An effect that a stage does not list is never constructed.
#pragma once

#include "dem/linear_coulomb_contact.hpp"
#include "dem/local_damping.hpp"
#include "dem/plate_control.hpp"
#include "core/effect.hpp"
#include "pfv/fluid_params.hpp"

#include <memory>
#include <string>
#include <vector>

namespace gouge {

/// What the factories read: each effect's parameters as this stage sets them
/// (effects/stage_context.cpp fills them from the config), not the config itself.
struct EffectContext {
  const Scene& scene;
  std::string config_file;                       ///< for errors
  ContactLawParams contact_law{};                ///< contacts: [material], φ of this stage
  LocalDampingParams damping{};                  ///< damping: λ of this stage
  NormalStressServoParams plate_servo{};         ///< plate_servo: [plate_servo], σ_n target
  PlateDriveParams plate_drive{};                ///< plate_drive: the shear velocity
  ShearStressControlParams shear_stress_servo{}; ///< shear_stress_servo: its keys, τ target
  FluidParams fluid{};                           ///< pfv: [fluid]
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
