// The values each stage hands the effect factories (friction, damping, stresses,
// velocities), in one place, so programs and benchmarks build the same scene.
#pragma once

#include "config/scene_config.hpp"
#include "effects/registry.hpp"

namespace gouge {

/// The contact law of a stage: [material], with [compact] compaction_friction_angle_rad
/// as φ in "compact". Its tan_friction() is the φ the stage's observables use.
ContactLawParams stage_contact_law(const SceneConfig& config, const std::string& stage);

/// stage: "compact", "shear" or "inject". For inject, the shear stress servo's target is
/// shear_stress_ratio × tau_ss, which the caller passes.
EffectContext stage_context(const SceneConfig& config, const Scene& scene, const std::string& stage,
                            double tau_ss = 0);

/// The effect list of a stage's table.
const std::vector<std::string>& stage_effects(const SceneConfig& config, const std::string& stage);

} // namespace gouge
