#include "effects/simulation.hpp"

#include "dem/leapfrog.hpp"

#include <chrono>

namespace gouge {

namespace {
double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
} // namespace

Simulation::Simulation(Scene& scene, std::vector<std::unique_ptr<Effect>> effects)
    : scene_(scene), effects_(std::move(effects)), seconds_(effects_.size(), 0.0) {
  for (std::size_t k = 0; k < effects_.size(); ++k)
    for (int h = 0; h < 4; ++h)
      if (effects_[k]->hooks() & (1u << h)) at_[h].push_back(k);
}

bool Simulation::has(std::string_view name) const {
  for (const auto& e : effects_)
    if (e->name() == name) return true;
  return false;
}

void Simulation::save_state() {
  for (const auto& e : effects_)
    e->save_state(scene_);
}

void Simulation::step() {
  // The particles' forces and torques start from zero: the first effect at the forces
  // point zeroes them or overwrites them (Effect::set_forces), here only without one.
  double t0 = now();
  if (at_[1].empty()) zero_particle_forces(scene_);
  for (auto& plate : scene_.plates)
    plate.force.setZero();
  integration_seconds_ += now() - t0;

  auto run = [&](int hook, auto call) {
    for (std::size_t k : at_[hook]) {
      const double t = now();
      call(*effects_[k]);
      seconds_[k] += now() - t;
    }
  };
  run(0, [&](Effect& e) { e.before_forces(scene_); });
  bool first = true;
  run(1, [&](Effect& e) {
    if (first)
      e.set_forces(scene_);
    else
      e.add_forces(scene_);
    first = false;
  });
  t0 = now();
  collect_glued_forces(scene_);
  integration_seconds_ += now() - t0;
  run(2, [&](Effect& e) { e.before_integration(scene_); });
  t0 = now();
  integrate_leapfrog(scene_);
  integration_seconds_ += now() - t0;
  run(3, [&](Effect& e) { e.after_integration(scene_); });
  ++scene_.clock.step;
  scene_.clock.time += scene_.clock.dt;
  ++timed_steps_;
}

std::vector<EffectCost> Simulation::costs() const {
  std::vector<EffectCost> out;
  for (std::size_t k = 0; k < effects_.size(); ++k)
    out.push_back({std::string(effects_[k]->name()), seconds_[k]});
  out.push_back({"integration", integration_seconds_});
  return out;
}

void Simulation::reset_costs() {
  std::fill(seconds_.begin(), seconds_.end(), 0.0);
  integration_seconds_ = 0;
  timed_steps_ = 0;
}

} // namespace gouge
