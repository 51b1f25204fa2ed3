// Config keys declared once (issue 27). A section's struct keeps each default in its
// member initialiser; beside it, `declare_keys(Keys&, Section&)` lists every key of the
// section once, with its unit, the values it accepts and a one-line doc, and the rules
// between keys. The TOML reader (config/scene_config.cpp), its error messages and the key
// reference (`gouge-config --reference`, docs/config.md) all walk those lists.
//
// Adding a key: a member with its default in the struct, and one line in its
// declare_keys; nothing else (the reader, the messages and the reference follow).
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace gouge {

/// Closed or open bounds for a number; the default accepts every finite number.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
  bool max_open = false;
  static Range positive() { return {0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range non_negative() { return {0, std::numeric_limits<double>::infinity()}; }
};

/// Closed bounds for an integer.
struct IntRange {
  std::int64_t min = std::numeric_limits<std::int64_t>::min();
  std::int64_t max = std::numeric_limits<std::int64_t>::max();
};

/// What walks a section's declarations, in their order: the reader sets each field from
/// the TOML table and refuses a bad value; the reference prints each field as it is
/// (a default-constructed struct: the defaults).
class Keys {
public:
  virtual ~Keys() = default;
  virtual void number(std::string_view key, double& value, const char* unit, Range range,
                      const char* doc) = 0;
  virtual void integer(std::string_view key, std::int64_t& value, const char* unit, IntRange range,
                       const char* doc) = 0;
  /// An unsigned field (a seed) read as a non-negative integer.
  void integer(std::string_view key, std::uint64_t& value, const char* unit, const char* doc);
  virtual void boolean(std::string_view key, bool& value, const char* doc) = 0;
  /// One of two words, held as a bool: `off` is false, `on` is true.
  virtual void choice(std::string_view key, bool& value, const char* off, const char* on,
                      const char* doc) = 0;
  /// One of a few words, held as the word.
  virtual void word(std::string_view key, std::string& value, const std::vector<std::string>& words,
                    const char* doc) = 0;
  virtual void numbers(std::string_view key, std::vector<double>& values, const char* unit,
                       Range range, const char* doc) = 0;
  /// A stage's effects list: names of effects/registry.cpp (kEffectNames), each once, and
  /// every name of `required` (without which the stage cannot reach its goal).
  virtual void effects(std::string_view key, std::vector<std::string>& names,
                       const std::vector<std::string>& required, const char* doc) = 0;
  /// The next key declared has no default: a table without it is refused.
  virtual void required() = 0;
  /// The next key declared was called `old_key` before: a table may still give it under
  /// that name (a deprecated alias), but not under both.
  virtual void renamed(std::string_view old_key) = 0;
  /// A rule between keys, after they are declared: the reader refuses the table with
  /// "<key>: <message>" when `ok` is false (after its unknown keys); the reference states `rule`,
  /// or the message when `rule` is null (a message that names no value).
  virtual void check(bool ok, std::string_view key, const std::string& message,
                     const char* rule) = 0;
};

inline void Keys::integer(std::string_view key, std::uint64_t& value, const char* unit,
                          const char* doc) {
  auto v = static_cast<std::int64_t>(value);
  integer(key, v, unit, IntRange{0}, doc);
  value = static_cast<std::uint64_t>(v);
}

} // namespace gouge
