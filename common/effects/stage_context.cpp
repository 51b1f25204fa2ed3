#include "effects/stage_context.hpp"

#include "core/errors.hpp"

namespace gouge {

ContactLawParams stage_contact_law(const SceneConfig& cfg, const std::string& stage) {
  ContactLawParams law = cfg.material;
  if (stage == "compact") law.friction_angle_rad = cfg.compact.compaction_friction_angle_rad;
  return law;
}

EffectContext stage_context(const SceneConfig& cfg, const Scene& scene, const std::string& stage,
                            double tau_ss) {
  EffectContext c{.scene = scene, .config_file = cfg.file};
  c.contact_law = stage_contact_law(cfg, stage);
  const PlateServoParams& ps = cfg.plate_servo;
  c.plate_servo = {cfg.compact.normal_stress, ps.gain, ps.max_velocity, ps.integral_time};
  const ShearStressServoParams& ss = cfg.shear_stress_servo;
  c.shear_stress_servo = {0, ss.gain, ss.integral_time, ss.max_velocity};
  c.fluid = cfg.fluid;
  c.plate_drive.velocity = 0; // the plate stands unless the stage shears
  if (stage == "compact") {
    c.damping.coefficient = cfg.compact.damping;
  } else if (stage == "shear") {
    c.damping.coefficient = cfg.shear.damping;
    c.plate_drive.velocity = cfg.shear.velocity;
  } else if (stage == "inject") {
    c.damping.coefficient = cfg.inject.damping;
    c.shear_stress_servo.target_stress = cfg.inject.shear_stress_ratio * tau_ss;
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
