// gouge-config: validates a scene config and prints the named sections in a
// normal form (sorted keys, --set applied). The Makefile stores each stage's
// sections this way, so a stage reruns only when its own sections change.
// --reference prints every key's declaration instead (docs/config.md).
#include "config/key_reference.hpp"
#include "config/scene_config.hpp"
#include "core/errors.hpp"
#include "io/stage_cli.hpp"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <iterator>
#include <sstream>
#include <toml++/toml.h>

using namespace gouge;

int main(int argc, char** argv) {
  std::vector<std::string> sections;
  bool reference = false;
  StageSpec spec{
      .program = "gouge-config",
      .description = "Validate a scene config; print the named sections in normal form",
      .needs_config = false,
      .needs_in = false,
      .needs_out = false,
      .extra_flags = [&](CLI::App& app) {
        app.add_option("--sections", sections, "sections to print (default: all)")->delimiter(',');
        app.add_flag("--reference", reference,
                     "print the reference of every section and key (Markdown) and exit");
      }};
  return run_stage(argc, argv, spec, [&](const StageOptions& o) {
    if (reference) {
      std::cout << key_reference();
      return;
    }
    if (o.config.empty()) throw UserError("--config is required (or --reference)");
    load_scene_config(o.config, o.set); // validates everything, or throws a one-line error
    const auto& known_sections = config_sections();
    for (const auto& name : sections)
      if (std::none_of(known_sections.begin(), known_sections.end(),
                       [&](const ConfigSection& s) { return name == s.name; })) {
        std::string known;
        for (const ConfigSection& s : known_sections)
          known += (known.empty() ? "" : ", ") + std::string(s.name);
        throw UserError("--sections: '" + name + "' is not a config section (known: " + known +
                        ")");
      }
    toml::table root = toml::parse_file(o.config);
    for (const auto& s : o.set) {
      // Re-apply overrides on the raw table so they show in the printed sections.
      const auto eq = s.find('='), dot = s.find('.');
      const std::string sec = s.substr(0, dot), key = s.substr(dot + 1, eq - dot - 1);
      toml::table v;
      try {
        v = toml::parse("v = " + s.substr(eq + 1));
      } catch (const toml::parse_error&) {
        v = toml::table{{"v", s.substr(eq + 1)}};
      }
      if (!root.contains(sec)) root.insert(sec, toml::table{});
      root.get_as<toml::table>(sec)->insert_or_assign(key, *v.get("v"));
    }
    toml::table out;
    for (const auto& [k, v] : root) {
      const std::string name(k.str());
      bool wanted = sections.empty();
      for (const auto& s : sections)
        wanted = wanted || s == name;
      if (wanted) out.insert(name, v);
    }
    std::cout << out << "\n";
  });
}
