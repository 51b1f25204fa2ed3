// The values each stage hands the effect factories (friction, damping, stresses,
// velocities), in one place, so programs and benchmarks build the same scene.
#pragma once

#include "effects/registry.hpp"

namespace gouge {

/// stage: "compact", "shear" or "inject". For inject, shear_stress is
/// shear_stress_ratio × tau_ss, which the caller passes.
EffectContext stage_context(const SceneConfig& config, const Scene& scene, const std::string& stage,
                            double tau_ss = 0);

/// The effect list of a stage's table.
const std::vector<std::string>& stage_effects(const SceneConfig& config, const std::string& stage);

} // namespace gouge
