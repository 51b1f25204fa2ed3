// The "contacts" effect: the contact engine (contact/contact_engine.hpp: neighbour list,
// the contact law's parts on every candidate pair, the deterministic gather per particle
// and per plate) at the step's hooks.
#pragma once

#include "contact/contact_engine.hpp"
#include "core/effect.hpp"

namespace gouge {

class ContactEffect final : public Effect {
public:
  ContactEffect(const ContactEffectParams& params, const Scene& scene) : engine_(params, scene) {}
  std::string_view name() const override { return "contacts"; }
  unsigned hooks() const override { return kBeforeForces | kForces; }
  void before_forces(Scene& scene) override { engine_.keep_list(scene); }
  void add_forces(Scene& scene) override { engine_.forces(scene, false); }
  /// add_forces on forces not yet zeroed: each particle's force and torque are set to its
  /// sums instead of added to.
  void set_forces(Scene& scene) override { engine_.forces(scene, true); }
  void save_state(Scene& scene) const override { engine_.save_history(scene); }

  const ContactLawParams& law() const { return engine_.law(); }
  double tan_friction() const { return engine_.tan_friction(); }
  void set_friction_angle(double rad) { engine_.set_friction_angle(rad); }
  std::int64_t neighbour_builds() const { return engine_.neighbour_builds(); }
  /// See ContactEngine::use_direct_path.
  bool use_direct_path(bool on) { return engine_.use_direct_path(on); }
  bool direct_path() const { return engine_.direct_path(); }
  const ContactTimings& timings() const { return engine_.timings(); }
  void reset_timings() { engine_.reset_timings(); }
  const ContactEngine& engine() const { return engine_; }

private:
  ContactEngine engine_;
};

} // namespace gouge
