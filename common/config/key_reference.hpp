// The key reference: every section and key of a scene config as its declaration
// (config/keys.hpp) states it. `gouge-config --reference` prints it; docs/config.md
// is that output (tests/config checks that the two agree).
#pragma once

#include "config/scene_config.hpp"

#include <string>
#include <vector>

namespace gouge {

/// One declared key with the value it has in a config, as TOML text.
struct KeyInfo {
  std::string section;
  std::string key;
  std::string unit;
  std::string value;   ///< TOML, e.g. 0.5, "mixed", ["contacts", "pfv"]
  std::string accepts; ///< the values the reader accepts, in words
  std::string doc;
  bool required = false;
  std::string old_key; ///< a deprecated alias the reader still takes, or empty
};

/// A rule between keys of a section ("diameter_max: must be >= diameter_min").
struct KeyRule {
  std::string section;
  std::string key;
  std::string rule;
};

/// Every key of every section in declaration order, with the values of `config`.
std::vector<KeyInfo> describe_keys(SceneConfig& config);
std::vector<KeyRule> describe_rules(SceneConfig& config);

/// The reference (Markdown) of the defaults: a table per section, its rules and aliases.
std::string key_reference();

} // namespace gouge
