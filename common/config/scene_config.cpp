#include "config/scene_config.hpp"

#include "config/table_reader.hpp"
#include "core/errors.hpp"
#include "core/sha256.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>
#include <toml++/toml.h>

namespace gouge {

double expected_solid_volume(const SampleParams& p) {
  // Diameters uniform in [d0, d1]: the mean sphere volume is pi/6 E[d^3], and
  // E[d^3] = (d1^4 - d0^4) / (4 (d1 - d0)).
  const double d0 = p.diameter_min, d1 = p.diameter_max;
  const double mean_d3 =
      d1 > d0 ? (std::pow(d1, 4) - std::pow(d0, 4)) / (4 * (d1 - d0)) : d1 * d1 * d1;
  return double(p.count) * M_PI / 6 * mean_d3;
}

void declare_keys(Keys& k, SampleParams& p) {
  // The size of the sample is what a scene is about: no silent default.
  k.required();
  k.integer("count", p.count, "–", {2, 10'000'000}, "number of spheres");
  k.number("diameter_min", p.diameter_min, "m", Range::positive(), "smallest diameter");
  k.number("diameter_max", p.diameter_max, "m", Range::positive(),
           "largest diameter; diameters are uniform in between");
  k.check(p.diameter_max >= p.diameter_min, "diameter_max", "must be >= diameter_min", nullptr);
  k.number("density", p.density, "kg/m³", Range::positive(), "grain density");
  k.required();
  k.number("cell_x", p.cell_x, "m", Range::positive(), "periodic length along x");
  k.required();
  k.number("cell_z", p.cell_z, "m", Range::positive(), "periodic length along z");
  k.check(p.cell_x >= 4 * p.diameter_max, "cell_x", "must be at least 4 diameter_max", nullptr);
  k.check(p.cell_z >= 4 * p.diameter_max, "cell_z", "must be at least 4 diameter_max", nullptr);
  k.integer("seed", p.seed, "–", "random seed; the same seed gives the same sample everywhere");
  k.number("initial_solid_fraction", p.initial_solid_fraction, "–", {0.01, 0.35, false, false},
           "solid fraction of the loose generated box");
  // Compaction cannot pack spheres denser than random close packing (solid fraction 0.64):
  // a sample that would not fill one largest diameter between the plates even then is
  // crushed by them (the stage after compaction finds the plates overlapping the spheres).
  const double thickness = expected_solid_volume(p) / (0.64 * p.cell_x * p.cell_z);
  std::ostringstream s;
  s << "is too small for the cell: " << p.count << " spheres make a layer of about " << thickness
    << " m at most, under one diameter_max (" << p.diameter_max
    << " m); raise count or shrink cell_x and cell_z";
  k.check(thickness >= p.diameter_max, "count", s.str(),
          "the spheres make a layer at least one diameter_max thick at random close packing "
          "(solid fraction 0.64)");
}

namespace {
/// A section's declarations over its member of SceneConfig.
template <auto Member>
void declare_section(Keys& k, SceneConfig& c) {
  declare_keys(k, c.*Member);
}
} // namespace

const std::vector<ConfigSection>& config_sections() {
  static const std::vector<ConfigSection> table = {
      {"sample", "gouge-generate", &declare_section<&SceneConfig::sample>},
      {"material", "the contacts effect", &declare_section<&SceneConfig::material>},
      {"time", "every stage's time step", &declare_section<&SceneConfig::time>},
      {"plate_servo", "the plate_servo effect", &declare_section<&SceneConfig::plate_servo>},
      {"output", "every stage", &declare_section<&SceneConfig::output>},
      {"compact", "gouge-compact", &declare_section<&SceneConfig::compact>},
      {"shear", "gouge-shear", &declare_section<&SceneConfig::shear>},
      {"fluid", "the pfv effect", &declare_section<&SceneConfig::fluid>},
      {"shear_stress_servo", "the shear_stress_servo effect",
       &declare_section<&SceneConfig::shear_stress_servo>},
      {"inject", "gouge-inject", &declare_section<&SceneConfig::inject>},
      {"post", "gouge-post, and the porosity band of every stage",
       &declare_section<&SceneConfig::post>},
  };
  return table;
}

namespace {

/// "a" or "b"; "a", "b" or "c".
std::string one_of(const std::vector<std::string>& words) {
  std::string s;
  for (std::size_t i = 0; i < words.size(); ++i)
    s += (i == 0 ? "" : i + 1 == words.size() ? " or " : ", ") + ("\"" + words[i] + "\"");
  return s;
}

/// Walks a section's declarations over its TOML table: each field takes the table's
/// value, checked against its declaration, or keeps its default.
class TableKeys final : public Keys {
public:
  explicit TableKeys(TableReader& r) : r_(r) {}

  void number(std::string_view key, double& v, const char*, Range range, const char*) override {
    const std::string name = given_name(key);
    v = r_.number(name, v, range);
  }
  void integer(std::string_view key, std::int64_t& v, const char*, IntRange range,
               const char*) override {
    const std::string name = given_name(key);
    v = r_.integer(name, v, range.min, range.max);
  }
  void boolean(std::string_view key, bool& v, const char*) override {
    const std::string name = given_name(key);
    v = r_.boolean(name, v);
  }
  void choice(std::string_view key, bool& v, const char* off, const char* on,
              const char*) override {
    const std::string name = given_name(key);
    const std::string word = r_.string(name, v ? on : off);
    if (word != off && word != on)
      r_.fail(name, "must be \"" + std::string(off) + "\" or \"" + on + "\", not \"" + word + "\"");
    v = word == on;
  }
  void word(std::string_view key, std::string& v, const std::vector<std::string>& words,
            const char*) override {
    const std::string name = given_name(key);
    const std::string w = r_.string(name, v);
    if (std::find(words.begin(), words.end(), w) == words.end())
      r_.fail(name, "must be " + one_of(words) + ", not \"" + w + "\"");
    v = w;
  }
  void numbers(std::string_view key, std::vector<double>& v, const char*, Range range,
               const char*) override {
    const std::string name = given_name(key);
    v = r_.numbers(name, v, range);
  }
  /// Known names (those of effects/registry.cpp), each once, and the ones without which
  /// the stage cannot reach its goal (it would idle to max_steps).
  void effects(std::string_view key, std::vector<std::string>& v,
               const std::vector<std::string>& required, const char*) override {
    const std::string name = given_name(key);
    const std::vector<std::string> names = r_.strings(name, v);
    std::string known;
    for (const char* n : kEffectNames)
      known += (known.empty() ? "" : ", ") + std::string(n);
    for (std::size_t k = 0; k < names.size(); ++k) {
      if (std::find(std::begin(kEffectNames), std::end(kEffectNames), names[k]) ==
          std::end(kEffectNames))
        r_.fail(name, "unknown effect \"" + names[k] + "\" (known: " + known + ")");
      if (std::find(names.begin(), names.begin() + k, names[k]) != names.begin() + k)
        r_.fail(name, "\"" + names[k] + "\" is listed twice");
    }
    for (const std::string& need : required)
      if (std::find(names.begin(), names.end(), need) == names.end())
        r_.fail(name, "must list \"" + need + "\" (without it the stage cannot reach its goal)");
    v = names;
  }
  void required() override { required_ = true; }
  void renamed(std::string_view old_key) override { old_key_ = old_key; }
  /// A broken rule is reported after the unknown keys (a misspelt key is the likelier
  /// cause of a rule between defaults failing), the first one only.
  void check(bool ok, std::string_view key, const std::string& message, const char*) override {
    if (!ok && broken_key_.empty()) {
      broken_key_ = key;
      broken_message_ = message;
    }
  }
  /// Throws the first broken rule, if any.
  void finish_rules() const {
    if (!broken_key_.empty()) r_.fail(broken_key_, broken_message_);
  }

private:
  /// The name the table gives the key: its old name when only that is given (a deprecated
  /// alias). Refuses both names at once, and a required key that is absent.
  std::string given_name(std::string_view key) {
    std::string name(key);
    if (!old_key_.empty()) {
      if (r_.has(old_key_)) {
        if (r_.has(key)) r_.fail(old_key_, "is the old name of " + name + "; give only " + name);
        name = old_key_;
      }
      old_key_.clear();
    }
    if (required_) {
      required_ = false;
      if (!r_.has(name)) r_.fail(name, "is required");
    }
    return name;
  }

  TableReader& r_;
  bool required_ = false;
  std::string old_key_;
  std::string broken_key_, broken_message_;
};

/// "section.key=value": the value is read as a TOML value; a bare word is a string.
void apply_override(toml::table& root, const std::string& file, const std::string& text) {
  const auto eq = text.find('=');
  const auto dot = text.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq || dot == 0 || dot + 1 == eq)
    throw UserError("--set " + text + ": expected section.key=value");
  const std::string sec = text.substr(0, dot);
  const std::string key = text.substr(dot + 1, eq - dot - 1);
  const std::string value = text.substr(eq + 1);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    parsed = toml::table{{"v", value}};
  }
  if (!root.contains(sec)) root.insert(sec, toml::table{});
  auto* t = root.get_as<toml::table>(sec);
  if (!t) throw UserError(file + ": --set " + text + ": '" + sec + "' is not a table");
  t->insert_or_assign(key, *parsed.get("v"));
}

} // namespace

SceneConfig parse_scene_config(const std::string& text, const std::string& file,
                               const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    const auto& src = e.source();
    throw UserError(file + ":" + std::to_string(src.begin.line) + ": " +
                    std::string(e.description()));
  }
  for (const auto& o : overrides)
    apply_override(root, file, o);

  SceneConfig c;
  c.file = file;
  c.text = text;
  c.overrides = overrides;
  std::string all = text;
  for (const auto& o : overrides)
    all += "\n# --set " + o;
  c.sha256 = sha256_hex(all);

  const auto& sections = config_sections();
  for (const auto& [k, v] : root) {
    const std::string name(k.str()); // clang before 16 cannot capture a structured binding
    const bool known = std::any_of(sections.begin(), sections.end(),
                                   [&](const ConfigSection& s) { return name == s.name; });
    if (!known) throw UserError(file + ": [" + name + "]: unknown section");
    if (!v.is_table()) throw UserError(file + ": " + name + ": must be a table ([" + name + "])");
  }
  for (const ConfigSection& s : sections) {
    TableReader r(root.get_as<toml::table>(s.name), file, s.name);
    TableKeys keys(r);
    s.declare(keys, c);
    r.finish();
    keys.finish_rules();
  }
  return c;
}

SceneConfig load_scene_config(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UserError(path + ": cannot open config file");
  std::ostringstream s;
  s << in.rdbuf();
  return parse_scene_config(s.str(), path, overrides);
}

} // namespace gouge
