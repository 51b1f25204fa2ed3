#include "effects/stage_start.hpp"

#include "dem/time_step.hpp"
#include "effects/stage_context.hpp"

#include <cstdio>

namespace gouge {

Observables StageStart::measure(const Scene& scene) const {
  return gouge::measure(scene, tan_friction, band_exclusion);
}

StageStart start_stage(const StageOptions& o, const std::vector<std::string>& accepted_stages,
                       const std::string& stage) {
  StageStart s{.in = open_stage(o, accepted_stages, stage)};
  const SceneConfig& cfg = s.in.config;
  s.in.scene.clock.dt =
      choose_time_step(s.in.scene.particles, cfg.material.contact_modulus, cfg.time.step_factor,
                       cfg.time.allow_unstable_step, cfg.file);
  s.tan_friction = stage_contact_law(cfg, stage).tan_friction();
  s.band_exclusion = cfg.post.porosity_band_exclusion >= 0 ? cfg.post.porosity_band_exclusion
                                                           : 3 * cfg.sample.diameter_max;
  s.info = output_info(s.in, stage);
  return s;
}

StageTimer::StageTimer(const Scene& scene)
    : start_(std::chrono::steady_clock::now()), first_step_(scene.clock.step) {}

void StageTimer::stop(const Scene& scene) {
  seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  steps_ = scene.clock.step - first_step_;
}

double StageTimer::microseconds_per_step() const {
  return steps_ ? 1e6 * seconds_ / double(steps_) : 0.0;
}

double StageTimer::particle_steps_per_second(const Scene& scene) const {
  return seconds_ > 0 ? double(steps_) * double(scene.particles.size()) / seconds_ : 0.0;
}

void finish_stage(const StageOptions& o, Simulation& sim, TimeSeries& series, CheckpointInfo info,
                  const std::vector<std::string>& snapshot_patterns) {
  Scene& scene = sim.scene();
  info.results["dt"] = scene.clock.dt;
  sim.save_state();
  series.save(scene);
  series.write_csv(sibling_path(o.out, "", ".csv"));
  write_checkpoint(o.out, scene, info);
  if (!snapshot_patterns.empty()) publish_snapshots(o.out, snapshot_patterns);
  std::remove(resume_path(o.out).c_str());
}

} // namespace gouge
