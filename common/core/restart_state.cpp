#include "core/restart_state.hpp"

#include "core/errors.hpp"

namespace gouge {

double& state_value(Scene& scene, const std::string& group, const std::string& key) {
  StateArray& a = scene.state[group][key];
  if (a.real.size() != 1 || !a.integer.empty() || a.columns != 1) a = StateArray{{0.0}, {}, 1};
  return a.real[0];
}

std::int64_t& state_integer(Scene& scene, const std::string& group, const std::string& key) {
  StateArray& a = scene.state[group][key];
  if (a.integer.size() != 1 || !a.real.empty() || a.columns != 1) a = StateArray{{}, {0}, 1};
  return a.integer[0];
}

namespace {
const StateArray& one_value(const StateGroup& g, const std::string& group, const std::string& key,
                            bool integer) {
  const auto it = g.find(key);
  const std::string name = "/" + group + "/" + key;
  if (it == g.end()) throw UserError(name + ": missing");
  const StateArray& a = it->second;
  const std::size_t have = integer ? a.integer.size() : a.real.size();
  if (have != 1 || !(integer ? a.real.empty() : a.integer.empty()))
    throw UserError(name + ": expected one " + (integer ? "integer" : "number") + ", found " +
                    std::to_string(a.real.size()) + " real and " +
                    std::to_string(a.integer.size()) + " integer values");
  return a;
}
} // namespace

double state_value(const StateGroup& g, const std::string& group, const std::string& key) {
  return one_value(g, group, key, false).real[0];
}

std::int64_t state_integer(const StateGroup& g, const std::string& group, const std::string& key) {
  return one_value(g, group, key, true).integer[0];
}

std::vector<std::string> missing_state_keys(const Scene& scene, const std::string& group,
                                            const std::vector<std::string>& keys) {
  std::vector<std::string> missing;
  const auto g = scene.state.find(group);
  for (const auto& k : keys)
    if (g == scene.state.end() || !g->second.count(k)) missing.push_back(k);
  return missing;
}

} // namespace gouge
