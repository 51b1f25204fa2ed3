#include "effects/registry.hpp"

#include "core/errors.hpp"
#include "dem/contact_effect.hpp"
#include "dem/gravity.hpp"
#include "dem/local_damping.hpp"
#include "dem/plate_control.hpp"
#include "pfv/pfv_effect.hpp"

#include <algorithm>
#include <map>
#include <mutex>

namespace gouge {

namespace {

std::unique_ptr<Effect> make_contacts(const EffectContext& c) {
  ContactEffectParams p;
  p.law = c.contact_law;
  return std::make_unique<ContactEffect>(p, c.scene);
}

std::unique_ptr<Effect> make_damping(const EffectContext& c) {
  return std::make_unique<LocalDamping>(c.damping);
}

std::unique_ptr<Effect> make_plate_servo(const EffectContext& c) {
  return std::make_unique<NormalStressServo>(c.plate_servo, c.scene);
}

std::unique_ptr<Effect> make_plate_drive(const EffectContext& c) {
  return std::make_unique<PlateDrive>(c.plate_drive);
}

std::unique_ptr<Effect> make_shear_stress_servo(const EffectContext& c) {
  return std::make_unique<ShearStressServo>(c.shear_stress_servo, c.scene);
}

std::unique_ptr<Effect> make_pfv(const EffectContext& c) {
  return std::make_unique<pfv::PfvEffect>(c.fluid, c.scene);
}

std::unique_ptr<Effect> make_gravity(const EffectContext&) {
  return std::make_unique<Gravity>(GravityParams{});
}

std::mutex g_count_mutex;
std::map<std::string, std::int64_t>& counts() {
  static std::map<std::string, std::int64_t> m;
  return m;
}

} // namespace

const std::vector<EffectEntry>& effect_registry() {
  static const std::vector<EffectEntry> table = {
      {"contacts", "linear Coulomb contacts, neighbour list", &make_contacts},
      {"damping", "Cundall local damping", &make_damping},
      {"plate_servo", "top plate vertical servo on sigma_n", &make_plate_servo},
      {"plate_drive", "top plate at constant x velocity", &make_plate_drive},
      {"shear_stress_servo", "PI servo of the top plate x velocity on tau",
       &make_shear_stress_servo},
      {"pfv", "pore-scale finite-volume fluid (DEM-PFV)", &make_pfv},
      {"gravity", "gravity on free particles", &make_gravity},
  };
  return table;
}

std::vector<std::unique_ptr<Effect>> build_effects(const std::vector<std::string>& names,
                                                   const EffectContext& context,
                                                   const std::string& key) {
  const auto& table = effect_registry();
  std::vector<std::unique_ptr<Effect>> out;
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (std::find(names.begin(), names.begin() + k, names[k]) != names.begin() + k)
      throw UserError(context.config_file + ": " + key + ": '" + names[k] + "' is listed twice");
    auto it = std::find_if(table.begin(), table.end(),
                           [&](const EffectEntry& e) { return names[k] == e.name; });
    if (it == table.end()) {
      std::string known;
      for (const auto& e : table)
        known += (known.empty() ? "" : ", ") + std::string(e.name);
      throw UserError(context.config_file + ": " + key + ": unknown effect '" + names[k] +
                      "' (known: " + known + ")");
    }
  }
  for (const auto& n : names) {
    auto it =
        std::find_if(table.begin(), table.end(), [&](const EffectEntry& e) { return n == e.name; });
    out.push_back(it->make(context));
    std::lock_guard lock(g_count_mutex);
    ++counts()[n];
  }
  return out;
}

std::int64_t effect_constructions(const std::string& name) {
  std::lock_guard lock(g_count_mutex);
  auto it = counts().find(name);
  return it == counts().end() ? 0 : it->second;
}

} // namespace gouge
