#include "config/key_reference.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

namespace gouge {

namespace {

/// The shortest text that reads back as the same double (a TOML float or integer).
std::string show(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

/// A bound as a reader of the reference would write it (π/2 for the friction angles).
std::string bound(double v) {
  return v == M_PI / 2 ? "π/2" : show(v);
}

std::string accepts(const Range& r) {
  const bool lo = std::isfinite(r.min), hi = std::isfinite(r.max);
  if (lo && hi)
    return std::string(r.min_open ? "(" : "[") + bound(r.min) + ", " + bound(r.max) +
           (r.max_open ? ")" : "]");
  if (lo) return (r.min_open ? "> " : "≥ ") + bound(r.min);
  if (hi) return (r.max_open ? "< " : "≤ ") + bound(r.max);
  return "any number";
}

std::string accepts(const IntRange& r) {
  const bool lo = r.min != IntRange{}.min, hi = r.max != IntRange{}.max;
  if (lo && hi) return std::to_string(r.min) + " to " + std::to_string(r.max);
  if (lo) return "integer ≥ " + std::to_string(r.min);
  if (hi) return "integer ≤ " + std::to_string(r.max);
  return "any integer";
}

std::string quoted(const std::string& s) {
  return "\"" + s + "\"";
}

/// Walks the declarations and records each key as it stands.
class ListKeys final : public Keys {
public:
  ListKeys(std::vector<KeyInfo>& keys, std::vector<KeyRule>& rules) : keys_(keys), rules_(rules) {}
  void section(const char* name) { section_ = name; }

  void number(std::string_view key, double& v, const char* unit, Range range,
              const char* doc) override {
    add(key, unit, show(v), accepts(range), doc);
  }
  void integer(std::string_view key, std::int64_t& v, const char* unit, IntRange range,
               const char* doc) override {
    add(key, unit, std::to_string(v), accepts(range), doc);
  }
  void boolean(std::string_view key, bool& v, const char* doc) override {
    add(key, "bool", v ? "true" : "false", "true or false", doc);
  }
  void choice(std::string_view key, bool& v, const char* off, const char* on,
              const char* doc) override {
    add(key, "–", quoted(v ? on : off), quoted(off) + " or " + quoted(on), doc);
  }
  void word(std::string_view key, std::string& v, const std::vector<std::string>& words,
            const char* doc) override {
    std::string list;
    for (std::size_t i = 0; i < words.size(); ++i)
      list += (i == 0 ? "" : i + 1 == words.size() ? " or " : ", ") + quoted(words[i]);
    add(key, "–", quoted(v), list, doc);
  }
  void numbers(std::string_view key, std::vector<double>& v, const char* unit, Range range,
               const char* doc) override {
    std::string list;
    for (double x : v)
      list += (list.empty() ? "" : ", ") + show(x);
    add(key, unit, "[" + list + "]", "list, each " + accepts(range), doc);
  }
  void effects(std::string_view key, std::vector<std::string>& v,
               const std::vector<std::string>& required, const char* doc) override {
    std::string list, need;
    for (const auto& n : v)
      list += (list.empty() ? "" : ", ") + quoted(n);
    for (const auto& n : required)
      need += (need.empty() ? "" : ", ") + quoted(n);
    add(key, "–", "[" + list + "]", "effect names, each once, listing " + need, doc);
  }
  void required() override { required_ = true; }
  void renamed(std::string_view old_key) override { old_key_ = old_key; }
  void check(bool, std::string_view key, const std::string& message, const char* rule) override {
    rules_.push_back({section_, std::string(key), rule ? std::string(rule) : message});
  }

private:
  void add(std::string_view key, const char* unit, std::string value, std::string accepts,
           const char* doc) {
    keys_.push_back({section_, std::string(key), unit, std::move(value), std::move(accepts), doc,
                     required_, old_key_});
    required_ = false;
    old_key_.clear();
  }

  std::vector<KeyInfo>& keys_;
  std::vector<KeyRule>& rules_;
  std::string section_;
  bool required_ = false;
  std::string old_key_;
};

void describe(SceneConfig& config, std::vector<KeyInfo>& keys, std::vector<KeyRule>& rules) {
  ListKeys list(keys, rules);
  for (const ConfigSection& s : config_sections()) {
    list.section(s.name);
    s.declare(list, config);
  }
}

/// A table cell: a '|' would end it.
std::string cell(const std::string& s) {
  std::string out;
  for (char ch : s)
    out += ch == '|' ? std::string("\\|") : std::string(1, ch);
  return out;
}

} // namespace

std::vector<KeyInfo> describe_keys(SceneConfig& config) {
  std::vector<KeyInfo> keys;
  std::vector<KeyRule> rules;
  describe(config, keys, rules);
  return keys;
}

std::vector<KeyRule> describe_rules(SceneConfig& config) {
  std::vector<KeyInfo> keys;
  std::vector<KeyRule> rules;
  describe(config, keys, rules);
  return rules;
}

std::string key_reference() {
  SceneConfig defaults;
  std::vector<KeyInfo> keys;
  std::vector<KeyRule> rules;
  describe(defaults, keys, rules);
  std::ostringstream out;
  out << "# Config key reference\n\n"
         "<!-- Generated by `gouge-config --reference`; do not edit (tests/config checks it). "
         "-->\n\n"
         "Every section and key a scene config may hold, from the key declarations in the\n"
         "code (`declare_keys` beside each section's struct; `common/config/keys.hpp`). A\n"
         "config may leave out any key but the required ones, which then takes its default;\n"
         "an unknown section or key, or a value outside what a key accepts, is refused with a\n"
         "one-line error naming the file, the section and the key. `--set section.key=value`\n"
         "overrides a key on any program's command line.\n";
  for (const ConfigSection& s : config_sections()) {
    out << "\n## `[" << s.name << "]` (" << s.read_by << ")\n\n"
        << "| key | unit | default | accepts | meaning |\n|---|---|---|---|---|\n";
    for (const KeyInfo& k : keys)
      if (k.section == s.name)
        out << "| `" << k.key << "` | " << cell(k.unit) << " | "
            << (k.required ? "required" : "`" + cell(k.value) + "`") << " | " << cell(k.accepts)
            << " | " << cell(k.doc) << " |\n";
    bool first = true;
    for (const KeyRule& r : rules)
      if (r.section == s.name) {
        out << (first ? "\n" : "") << "- `" << r.key << "`: " << r.rule << "\n";
        first = false;
      }
    for (const KeyInfo& k : keys)
      if (k.section == s.name && !k.old_key.empty()) {
        out << (first ? "\n" : "") << "- `" << k.old_key << "` is the old name of `" << k.key
            << "`: still read (a deprecated alias); giving both is refused.\n";
        first = false;
      }
  }
  return out.str();
}

} // namespace gouge
