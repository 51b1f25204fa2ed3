// The step loop: calls each listed effect at the hooks it declares, then the
// leapfrog integrator, and keeps the wall time spent in each.
//   forces zeroed → before_forces → add_forces → glued forces to plates →
//   before_integration (servos, damping) → leapfrog → after_integration → clock
#pragma once

#include "core/effect.hpp"

#include <memory>
#include <string>
#include <vector>

namespace gouge {

struct EffectCost {
  std::string name; ///< effect name, or "integration"
  double seconds = 0;
};

class Simulation {
public:
  Simulation(Scene& scene, std::vector<std::unique_ptr<Effect>> effects);
  void step();
  Scene& scene() { return scene_; }
  const Scene& scene() const { return scene_; }

  /// The listed effect of type T, or nullptr.
  template <class T>
  T* find() const {
    for (const auto& e : effects_)
      if (auto* t = dynamic_cast<T*>(e.get())) return t;
    return nullptr;
  }
  bool has(std::string_view name) const;
  /// Every effect's save_state(): call before writing a checkpoint.
  void save_state();
  const std::vector<std::unique_ptr<Effect>>& effects() const { return effects_; }

  /// Wall time per effect (all hooks) and for integration since the last reset.
  std::vector<EffectCost> costs() const;
  std::int64_t timed_steps() const { return timed_steps_; }
  void reset_costs();

private:
  Scene& scene_;
  std::vector<std::unique_ptr<Effect>> effects_;
  std::vector<std::size_t> at_[4]; ///< effect indices per hook
  std::vector<double> seconds_;
  double integration_seconds_ = 0;
  std::int64_t timed_steps_ = 0;
};

} // namespace gouge
