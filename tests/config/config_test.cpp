// Config validation: every bad case is a one-line error naming the file and key path.
#include "config/key_reference.hpp"
#include "config/scene_config.hpp"
#include "core/errors.hpp"
#include "effects/registry.hpp"
#include "effects/stage_context.hpp"

#include <cmath>
#include <fstream>
#include <gtest/gtest.h>
#include <iterator>
#include <sstream>

using namespace gouge;

namespace {
const char* kGood = R"(
[sample]
count = 300
cell_x = 1e-3
cell_z = 1e-3
[material]
contact_modulus = 1e9
)";

std::string error_of(const std::string& text, const std::vector<std::string>& set = {}) {
  try {
    parse_scene_config(text, "scene.toml", set);
  } catch (const UserError& e) {
    return e.what();
  }
  return "";
}
} // namespace

TEST(Config, GoodFileLoadsWithDefaults) {
  const SceneConfig c = parse_scene_config(kGood, "scene.toml", {});
  EXPECT_EQ(c.sample.count, 300);
  EXPECT_DOUBLE_EQ(c.material.stiffness_ratio, 0.25);
  EXPECT_DOUBLE_EQ(c.compact.normal_stress, 5e6);
  EXPECT_EQ(c.sha256.size(), 64u);
}

TEST(Config, UnknownKeyNamesFileSectionAndKey) {
  const std::string e = error_of(std::string(kGood) + "[compact]\nnormal_stres = 5e6\n");
  EXPECT_EQ(e, "scene.toml: [compact] normal_stres: unknown key");
}

TEST(Config, UnknownSection) {
  EXPECT_EQ(error_of(std::string(kGood) + "[shaer]\nvelocity = 1\n"),
            "scene.toml: [shaer]: unknown section");
}

TEST(Config, NegativeStiffnessIsOutOfRange) {
  const std::string e = error_of(
      "[sample]\ncount = 300\ncell_x = 1e-3\ncell_z = 1e-3\n[material]\ncontact_modulus = -1e9\n");
  EXPECT_EQ(e, "scene.toml: [material] contact_modulus: must be > 0 (got -1e+09)");
}

TEST(Config, WrongType) {
  EXPECT_EQ(error_of("[sample]\ncount = \"many\"\ncell_x = 1e-3\ncell_z = 1e-3\n"),
            "scene.toml: [sample] count: must be an integer");
  EXPECT_EQ(error_of(std::string(kGood) + "[compact]\neffects = \"contacts\"\n"),
            "scene.toml: [compact] effects: must be an array of strings");
}

TEST(Config, MissingRequiredKey) {
  EXPECT_EQ(error_of("[sample]\ncount = 100\ncell_x = 1e-3\n"),
            "scene.toml: [sample] cell_z: is required");
}

TEST(Config, SyntaxErrorNamesLine) {
  EXPECT_NE(error_of("[sample\ncount = 1\n").find("scene.toml:1:"), std::string::npos);
}

TEST(Config, UnstableStepRefusedUnlessForced) {
  const std::string base = std::string(kGood) + "[time]\nstep_factor = 1.2\n";
  EXPECT_NE(error_of(base).find("[time] step_factor"), std::string::npos);
  EXPECT_EQ(error_of(base + "allow_unstable_step = true\n"), "");
}

TEST(Config, SetOverridesAndChecksItsForm) {
  const SceneConfig c = parse_scene_config(kGood, "scene.toml", {"shear.velocity=0.05"});
  EXPECT_DOUBLE_EQ(c.shear.velocity, 0.05);
  EXPECT_NE(c.sha256, parse_scene_config(kGood, "scene.toml", {}).sha256);
  EXPECT_EQ(error_of(kGood, {"shear.velocityy=1"}), "scene.toml: [shear] velocityy: unknown key");
  EXPECT_NE(error_of(kGood, {"velocity"}).find("expected section.key=value"), std::string::npos);
  EXPECT_EQ(error_of(kGood, {"material.contact_modulus=abc"}),
            "scene.toml: [material] contact_modulus: must be a number");
}

// The pressure solve's precision is one of two names; anything else is refused
// with the file, section and key, and the default is the mixed solve.
TEST(Config, SolvePrecisionIsDoubleOrMixed) {
  EXPECT_TRUE(parse_scene_config(kGood, "scene.toml", {}).fluid.mixed_precision_solve);
  const SceneConfig d =
      parse_scene_config(kGood, "scene.toml", {"fluid.solve_precision=\"double\""});
  EXPECT_FALSE(d.fluid.mixed_precision_solve);
  EXPECT_EQ(error_of(kGood, {"fluid.solve_precision=\"float\""}),
            "scene.toml: [fluid] solve_precision: must be \"double\" or \"mixed\", not \"float\"");
  EXPECT_NE(error_of(kGood, {"fluid.solve_tolerance=1e-3"}).find("[fluid] solve_tolerance"),
            std::string::npos);
}

// [fluid] remesh_lag is a step count: 0 (the synchronous remesh) by default,
// any count >= 0 taken, a negative one refused naming the file and the key.
TEST(Config, RemeshLagIsANonNegativeStepCount) {
  EXPECT_EQ(parse_scene_config(kGood, "scene.toml", {}).fluid.remesh_lag, 0);
  EXPECT_EQ(parse_scene_config(kGood, "scene.toml", {"fluid.remesh_lag=40"}).fluid.remesh_lag, 40);
  EXPECT_NE(error_of(kGood, {"fluid.remesh_lag=-1"}).find("scene.toml: [fluid] remesh_lag"),
            std::string::npos)
      << error_of(kGood, {"fluid.remesh_lag=-1"});
}

// YADE's conductance clamp is off unless asked for by name, with YADE's ratios by
// default; a wrong name, a negative ratio or an upper ratio below the lower one is
// refused with the file, section and key.
TEST(Config, ConductanceClampIsNoneOrYade) {
  const SceneConfig d = parse_scene_config(kGood, "scene.toml", {});
  EXPECT_FALSE(d.fluid.yade_conductance_clamp);
  EXPECT_EQ(d.fluid.conductance_clamp_min_ratio, 1e-4);
  EXPECT_EQ(d.fluid.conductance_clamp_max_ratio, 100.0);
  const SceneConfig y = parse_scene_config(
      kGood, "scene.toml",
      {"fluid.conductance_clamp=\"yade\"", "fluid.conductance_clamp_max_ratio=50"});
  EXPECT_TRUE(y.fluid.yade_conductance_clamp);
  EXPECT_EQ(y.fluid.conductance_clamp_max_ratio, 50.0);
  EXPECT_EQ(error_of(kGood, {"fluid.conductance_clamp=\"on\""}),
            "scene.toml: [fluid] conductance_clamp: must be \"none\" or \"yade\", not \"on\"");
  EXPECT_NE(error_of(kGood, {"fluid.conductance_clamp_min_ratio=-1"})
                .find("scene.toml: [fluid] conductance_clamp_min_ratio: must be >= 0"),
            std::string::npos);
  EXPECT_EQ(
      error_of(kGood,
               {"fluid.conductance_clamp_min_ratio=1", "fluid.conductance_clamp_max_ratio=0.5"}),
      "scene.toml: [fluid] conductance_clamp_max_ratio: must be >= conductance_clamp_min_ratio");
}

// The injection's relaxation (issue 25, item 3): on by default with the group's damping and
// tolerance; relax_max_steps = 0 turns it off; each key is range-checked by name.
TEST(Config, InjectRelaxationKeys) {
  const SceneConfig d = parse_scene_config(kGood, "scene.toml", {});
  EXPECT_EQ(d.inject.relax_max_steps, 100000);
  EXPECT_EQ(d.inject.relax_damping, 0.3);
  EXPECT_EQ(d.inject.relax_tolerance, 1e-3);
  EXPECT_EQ(
      parse_scene_config(kGood, "scene.toml", {"inject.relax_max_steps=0"}).inject.relax_max_steps,
      0);
  for (const char* bad : {"inject.relax_damping=1", "inject.relax_tolerance=0",
                          "inject.relax_plate_velocity=-1", "inject.relax_check_interval=0",
                          "inject.relax_max_velocity=0", "inject.relax_max_steps=-5"}) {
    const std::string key = std::string(bad).substr(7, std::string(bad).find('=') - 7);
    EXPECT_NE(error_of(kGood, {bad}).find("scene.toml: [inject] " + key + ": must be"),
              std::string::npos)
        << bad << ": " << error_of(kGood, {bad});
  }
}

TEST(Config, InjectFluidModelIsPfvOrDrained) {
  EXPECT_EQ(parse_scene_config(kGood, "scene.toml", {}).inject.fluid_model, "pfv");
  EXPECT_EQ(
      parse_scene_config(kGood, "scene.toml", {"inject.fluid_model=drained"}).inject.fluid_model,
      "drained");
  EXPECT_EQ(error_of(kGood, {"inject.fluid_model=undrained"}),
            "scene.toml: [inject] fluid_model: must be \"pfv\" or \"drained\", not "
            "\"undrained\"");
}

// Effects lists are checked when the config is read (gouge-config and gouge-generate refuse a
// bad one, not the stage that builds them hours later): known names, each once, and the
// effects without which the stage idles to max_steps.
TEST(Config, EffectsListsAreChecked) {
  EXPECT_EQ(error_of(std::string(kGood) + "[compact]\neffects = [\"contacts\", \"bogus\"]\n"),
            "scene.toml: [compact] effects: unknown effect \"bogus\" (known: contacts, damping, "
            "plate_servo, plate_drive, shear_stress_servo, pfv, gravity)");
  EXPECT_EQ(error_of(std::string(kGood) + "[compact]\neffects = []\n"),
            "scene.toml: [compact] effects: must list \"contacts\" (without it the stage cannot "
            "reach its goal)");
  EXPECT_EQ(error_of(std::string(kGood) +
                     "[shear]\neffects = [\"contacts\", \"plate_servo\", \"contacts\"]\n"),
            "scene.toml: [shear] effects: \"contacts\" is listed twice");
  EXPECT_EQ(error_of(std::string(kGood) + "[inject]\neffects = [\"contacts\", \"plate_servo\"]\n"),
            "scene.toml: [inject] effects: must list \"pfv\" (without it the stage cannot reach "
            "its goal)");
}

// The names the config accepts are exactly the registry's (two lists, one vocabulary).
TEST(Config, EffectNamesAreTheRegistrys) {
  std::vector<std::string> config(std::begin(kEffectNames), std::end(kEffectNames)), registry;
  for (const auto& e : effect_registry())
    registry.push_back(e.name);
  EXPECT_EQ(config, registry);
}

// A sample too small for its cell is refused when the config is read: even at random close
// packing (solid fraction 0.64) 2 spheres of ~0.1 mm in a 1 mm cell make a layer of a few
// micrometres, and the plates would crush them (the issue's count = 2 compaction).
TEST(Config, SampleTooThinForItsCellIsRefused) {
  const std::string e = error_of("[sample]\ncount = 2\ncell_x = 1e-3\ncell_z = 1e-3\n");
  EXPECT_EQ(e.rfind("scene.toml: [sample] count: is too small for the cell: 2 spheres", 0), 0u)
      << e;
  EXPECT_EQ(error_of("[sample]\ncount = 300\ncell_x = 1e-3\ncell_z = 1e-3\n"), "");
}

// [compact] friction_angle_rad was renamed compaction_friction_angle_rad (it shared its
// name with [material]'s, a different angle). The old name is a deprecated alias, so old
// configs and the configs stored in old checkpoints still load to the same value; both
// names at once are refused, since the two could disagree.
TEST(Config, CompactionFrictionKeepsItsOldNameAsAnAlias) {
  const SceneConfig now = parse_scene_config(
      std::string(kGood) + "[compact]\ncompaction_friction_angle_rad = 0.1\n", "scene.toml", {});
  const SceneConfig old = parse_scene_config(
      std::string(kGood) + "[compact]\nfriction_angle_rad = 0.1\n", "scene.toml", {});
  EXPECT_EQ(now.compact.compaction_friction_angle_rad, 0.1);
  EXPECT_EQ(old.compact.compaction_friction_angle_rad, 0.1);
  EXPECT_EQ(error_of(std::string(kGood) +
                     "[compact]\nfriction_angle_rad = 0.1\ncompaction_friction_angle_rad = 0.1\n"),
            "scene.toml: [compact] friction_angle_rad: is the old name of "
            "compaction_friction_angle_rad; give only compaction_friction_angle_rad");
  EXPECT_EQ(error_of(std::string(kGood) + "[compact]\nfriction_angle_rad = 2\n"),
            "scene.toml: [compact] friction_angle_rad: must be >= 0 and < 1.5708 (got 2)");
}

// The reader and the reference walk the same declarations: a config that gives every
// declared key its default, as the reference writes it, loads, and reads back exactly
// those values (the reference prints each number in its shortest round-trip form, so
// equal text is an equal double). A key the reader did not know would be refused as an
// unknown key; one it read into another field would change a value.
TEST(Config, EveryDeclaredKeyReadsBackItsReferenceValue) {
  SceneConfig defaults;
  const std::vector<KeyInfo> declared = describe_keys(defaults);
  std::string text;
  std::string section;
  for (const KeyInfo& k : declared) {
    if (k.section != section) text += "[" + (section = k.section) + "]\n";
    text += k.key + " = " + k.value + "\n";
  }
  SceneConfig loaded = parse_scene_config(text, "all-keys.toml", {});
  const std::vector<KeyInfo> read = describe_keys(loaded);
  ASSERT_EQ(read.size(), declared.size());
  for (std::size_t i = 0; i < read.size(); ++i)
    EXPECT_EQ(read[i].value, declared[i].value) << read[i].section << "." << read[i].key;
  EXPECT_GT(declared.size(), 60u); // every section declares its keys
}

// docs/config.md is the output of gouge-config --reference, regenerated with
//   build/bin/gouge-config --reference > docs/config.md
// whenever a declaration changes; a stale copy fails here.
TEST(Config, DocsConfigIsTheGeneratedReference) {
  std::ifstream in(std::string(GOUGE_SOURCE_DIR) + "/docs/config.md", std::ios::binary);
  ASSERT_TRUE(in) << "docs/config.md is missing";
  std::ostringstream s;
  s << in.rdbuf();
  EXPECT_EQ(s.str(), key_reference())
      << "regenerate: build/bin/gouge-config --reference > docs/config.md";
}

// Each effect gets its own parameters from the stage, not the config: the contact law's
// φ is the compaction angle only in compact, the plate stands unless the stage shears,
// and the shear stress servo's target is the inject ratio times tau_ss.
TEST(Config, StageContextGivesEachEffectItsParameters) {
  const SceneConfig c = parse_scene_config(kGood, "scene.toml", {});
  Scene scene;
  const EffectContext compact = stage_context(c, scene, "compact");
  const EffectContext shear = stage_context(c, scene, "shear");
  const EffectContext inject = stage_context(c, scene, "inject", 2e6);
  EXPECT_EQ(compact.contact_law.friction_angle_rad, c.compact.compaction_friction_angle_rad);
  EXPECT_EQ(shear.contact_law.friction_angle_rad, c.material.friction_angle_rad);
  EXPECT_EQ(inject.contact_law.friction_angle_rad, c.material.friction_angle_rad);
  EXPECT_EQ(stage_contact_law(c, "shear").tan_friction(), std::tan(c.material.friction_angle_rad));
  EXPECT_EQ(compact.plate_drive.velocity, 0.0);
  EXPECT_EQ(shear.plate_drive.velocity, c.shear.velocity);
  EXPECT_EQ(compact.damping.coefficient, c.compact.damping);
  EXPECT_EQ(inject.shear_stress_servo.target_stress, c.inject.shear_stress_ratio * 2e6);
  EXPECT_EQ(shear.plate_servo.target_stress, c.compact.normal_stress);
  EXPECT_EQ(shear.plate_servo.integral_time, c.plate_servo.integral_time);
}
