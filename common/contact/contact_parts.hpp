// The one table of the contact law's parts, looked up by name (the idea of LAMMPS's
// gran_sub_mod_register.cpp, without macros): a scene lists its parts in [material]
// (normal, tangential, rolling) and the engine takes each from here. A part's kernel is
// its own header (normal_linear.hpp, tangential_coulomb.hpp, rolling_elastic_plastic.hpp);
// "none" is a part that the engine skips, at no cost.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace gouge::contact_parts {

/// What a part of the law provides.
enum class Role { normal, tangential, rolling };

/// Every part, by role; the engine switches on the id.
enum class PartId { linear_normal, coulomb_tangential, no_rolling, elastic_plastic_rolling };

struct PartEntry {
  std::string_view name; ///< as written in [material]
  std::string_view doc;
  Role role;
  PartId id;
};

inline constexpr PartEntry kParts[] = {
    {"linear", "F_n = k_n δ (normal_linear.hpp)", Role::normal, PartId::linear_normal},
    {"coulomb",
     "incremental F_t, rotated with the frame, |F_t| ≤ F_n tan φ (tangential_coulomb.hpp)",
     Role::tangential, PartId::coulomb_tangential},
    {"none", "no rolling resistance", Role::rolling, PartId::no_rolling},
    {"elastic_plastic",
     "M_r against the relative rolling rotation, |M_r| ≤ η_r min(r_i, r_j) F_n "
     "(rolling_elastic_plastic.hpp)",
     Role::rolling, PartId::elastic_plastic_rolling},
};

/// The names a role may take, in table order (for the config key's list of words).
inline std::vector<std::string> part_names(Role role) {
  std::vector<std::string> names;
  for (const PartEntry& p : kParts)
    if (p.role == role) names.emplace_back(p.name);
  return names;
}

/// The part of that role and name (the config reader refuses any other name before).
inline PartId find_part(Role role, std::string_view name) {
  for (const PartEntry& p : kParts)
    if (p.role == role && p.name == name) return p.id;
  throw std::invalid_argument("no contact part \"" + std::string(name) + "\" for this role");
}

} // namespace gouge::contact_parts
