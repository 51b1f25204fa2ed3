#include "effects/stage_context.hpp"

#include "core/errors.hpp"

namespace gouge {

EffectContext stage_context(const SceneConfig& cfg, const Scene& scene, const std::string& stage,
                            double tau_ss) {
  EffectContext c{cfg, scene};
  c.normal_stress = cfg.compact.normal_stress;
  if (stage == "compact") {
    c.friction_angle_rad = cfg.compact.friction_angle_rad;
    c.damping = cfg.compact.damping;
  } else if (stage == "shear") {
    c.friction_angle_rad = cfg.material.friction_angle_rad;
    c.damping = cfg.shear.damping;
    c.shear_velocity = cfg.shear.velocity;
  } else if (stage == "inject") {
    c.friction_angle_rad = cfg.material.friction_angle_rad;
    c.damping = cfg.inject.damping;
    c.shear_stress = cfg.inject.shear_stress_ratio * tau_ss;
  } else {
    throw UserError("no effect context for stage '" + stage + "'");
  }
  return c;
}

const std::vector<std::string>& stage_effects(const SceneConfig& cfg, const std::string& stage) {
  if (stage == "compact") return cfg.compact.effects;
  if (stage == "shear") return cfg.shear.effects;
  if (stage == "inject") return cfg.inject.effects;
  throw UserError("no effect list for stage '" + stage + "'");
}

} // namespace gouge
