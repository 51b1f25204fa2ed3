// Restart state under named keys (checkpoint schema 2): every number an effect or a stage
// keeps between steps is its own dataset /<group>/<key> of one value, so a reader (or a
// later version) finds it by its name, not by its place in an array. Arrays stay arrays
// only where every element is the same quantity (positions, pressures, the time series).
#pragma once

#include "core/scene.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace gouge {

/// The number /<group>/<key>, created as 0 when absent (or not one real value). The
/// reference stays valid while the key exists: std::map nodes do not move.
double& state_value(Scene& scene, const std::string& group, const std::string& key);
/// The integer /<group>/<key>, created as 0 when absent (or not one integer value).
std::int64_t& state_integer(Scene& scene, const std::string& group, const std::string& key);

/// The number /<group>/<key> of a group read back; UserError "/<group>/<key>: missing" or
/// "...: has N values, expected 1" otherwise.
double state_value(const StateGroup& g, const std::string& group, const std::string& key);
std::int64_t state_integer(const StateGroup& g, const std::string& group, const std::string& key);

/// The keys of `keys` that /<group> lacks (empty: all present).
std::vector<std::string> missing_state_keys(const Scene& scene, const std::string& group,
                                            const std::vector<std::string>& keys);

} // namespace gouge
