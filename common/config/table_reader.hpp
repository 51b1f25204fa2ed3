// Typed, validated access to one TOML table. Every key read is remembered, so
// finish() can reject keys nobody asked for (typos). Errors are one line naming
// the file and the key path: "demo.toml: [compact] normal_stress: must be > 0 (got -1)".
#pragma once

#include "config/keys.hpp"

#include <cstdint>
#include <limits>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace toml {
inline namespace v3 {
class table;
}
} // namespace toml

namespace gouge {

class TableReader {
public:
  /// table may be null (section absent): every key then takes its default.
  TableReader(const toml::table* table, std::string file, std::string section);

  double number(std::string_view key, double fallback, Range range = {});
  double required_number(std::string_view key, Range range = {});
  std::int64_t integer(std::string_view key, std::int64_t fallback,
                       std::int64_t min = std::numeric_limits<std::int64_t>::min(),
                       std::int64_t max = std::numeric_limits<std::int64_t>::max());
  bool boolean(std::string_view key, bool fallback);
  std::string string(std::string_view key, std::string fallback);
  std::vector<std::string> strings(std::string_view key, std::vector<std::string> fallback);
  std::vector<double> numbers(std::string_view key, std::vector<double> fallback, Range range = {});
  bool has(std::string_view key) const;

  /// Throws UserError naming the first key that was never read.
  void finish() const;
  /// Throws UserError "<file>: [section] key: message".
  [[noreturn]] void fail(std::string_view key, std::string_view message) const;

private:
  const toml::table* table_;
  std::string file_;
  std::string section_;
  std::set<std::string, std::less<>> read_;
};

} // namespace gouge
