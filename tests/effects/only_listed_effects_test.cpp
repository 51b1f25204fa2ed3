// A scene simulates only what it lists (docs/design.md §3.2): an effect left out of a stage's
// list is never constructed, a dry scene builds no pore triangulation, and the step loop
// spends time only in the listed effects and the integrator.
#include "config/scene_config.hpp"
#include "core/errors.hpp"
#include "dem/plate_glue.hpp"
#include "dem/time_step.hpp"
#include "effects/registry.hpp"
#include "effects/simulation.hpp"
#include "effects/stage_context.hpp"
#include "io/checkpoint.hpp"
#include "pfv/periodic_triangulation.hpp"
#include "stage_runner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>

using namespace gouge;
using namespace gouge::testing;

namespace {

std::map<std::string, std::int64_t> construction_counts() {
  std::map<std::string, std::int64_t> m;
  for (const auto& e : effect_registry())
    m[e.name] = effect_constructions(e.name);
  return m;
}

bool listed(const std::vector<std::string>& names, const std::string& n) {
  return std::find(names.begin(), names.end(), n) != names.end();
}

/// Builds the stage's effects on `checkpoint` and runs `steps` steps; checks that exactly
/// the listed effects were constructed (once each) and are the only ones timed.
void expect_only_listed(const std::string& stage, const std::string& checkpoint, int steps,
                        double tau_ss = 0) {
  const SceneConfig cfg = load_scene_config(source_path("tests/reference/tiny.toml"), {});
  Scene scene = read_checkpoint(checkpoint, nullptr, {});
  scene.clock.dt = choose_time_step(scene.particles, cfg.material.contact_modulus,
                                    cfg.time.step_factor, false, cfg.file);
  if (stage == "shear") glue_to_plates(scene, 0);
  const auto& names = stage_effects(cfg, stage);
  const auto before = construction_counts();
  Simulation sim(scene, build_effects(names, stage_context(cfg, scene, stage, tau_ss), stage));
  for (int k = 0; k < steps; ++k)
    sim.step();
  const auto after = construction_counts();
  for (const auto& [name, count] : after)
    EXPECT_EQ(count - before.at(name), listed(names, name) ? 1 : 0)
        << stage << ": effect '" << name << "' constructed the wrong number of times";
  std::vector<std::string> timed;
  for (const auto& c : sim.costs())
    timed.push_back(c.name);
  std::vector<std::string> expected = names;
  expected.push_back("integration");
  std::sort(timed.begin(), timed.end());
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(timed, expected) << stage << ": the step loop times exactly its listed effects";
}

} // namespace

// Catches: a stage or the registry building an effect it was not asked for (e.g. the
// fluid or gravity made "just in case"), or the step loop calling one.
TEST(OnlyListedEffects, DryStagesBuildNeitherFluidNorTriangulation) {
  const std::int64_t triangulations = pfv::triangulations_built();
  expect_only_listed("compact", source_path("tests/reference/generate.h5"), 200);
  expect_only_listed("shear", source_path("tests/reference/compact.h5"), 200);
  EXPECT_EQ(pfv::triangulations_built(), triangulations)
      << "a scene without 'pfv' built a pore triangulation";
}

// The counterpart, so that the dry test can fail: listing 'pfv' builds the fluid and its
// triangulation (at construction and at each remesh).
TEST(OnlyListedEffects, InjectionBuildsTheFluidItLists) {
  const std::int64_t triangulations = pfv::triangulations_built();
  const std::int64_t fluids = effect_constructions("pfv");
  expect_only_listed("inject", source_path("tests/reference/shear.h5"), 20, 1e6);
  EXPECT_EQ(effect_constructions("pfv"), fluids + 1);
  EXPECT_GT(pfv::triangulations_built(), triangulations);
}

// An unknown name is refused before anything is built.
TEST(OnlyListedEffects, UnknownEffectIsRefusedBeforeBuilding) {
  const SceneConfig cfg = load_scene_config(source_path("tests/reference/tiny.toml"), {});
  Scene scene = read_checkpoint(source_path("tests/reference/compact.h5"), nullptr, {});
  const auto before = construction_counts();
  EXPECT_THROW(build_effects({"contacts", "magnetism"}, stage_context(cfg, scene, "shear"),
                             "[shear] effects"),
               UserError);
  EXPECT_EQ(construction_counts(), before) << "nothing is built when the list has an error";
}
