// [fluid] conductance_clamp = "yade": YADE's clampKValues on the same packing as YADE,
// against the numbers YADE 2023.02a computed on it (bench/yade/).
#include "../support/stage_runner.hpp"
#include "config/scene_config.hpp"
#include "io/checkpoint.hpp"
#include "pfv/permeability.hpp"
#include "pfv/pfv_effect.hpp"
#include "pfv/pore_network_builder.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace gouge::pfv {
namespace {

struct YadeRow {
  double ky = 0, global_conductance = 0;
  std::size_t cells = 0;
};

/// bench/yade/yade_permeability.csv: clamp,k_y,globalK,cells after # comments.
std::map<std::string, YadeRow> yade_reference() {
  std::ifstream f(gouge::testing::source_path("bench/yade/yade_permeability.csv"));
  std::map<std::string, YadeRow> rows;
  std::string line;
  bool header = true;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    std::istringstream in(line);
    std::string name, ky, global, cells;
    std::getline(in, name, ',');
    std::getline(in, ky, ',');
    std::getline(in, global, ',');
    std::getline(in, cells, ',');
    rows[name] = {std::stod(ky), std::stod(global), std::stoul(cells)};
  }
  return rows;
}

/// The committed packing (gouge-compact with configs/test_small.toml) and its config text.
Scene committed_packing(std::string* config_toml = nullptr) {
  CheckpointInfo info;
  const Scene s = read_checkpoint(
      gouge::testing::source_path("bench/yade/clamp_packing.h5"), &info, {});
  if (config_toml) *config_toml = info.config_toml;
  return s;
}

struct Measured {
  PoreNetwork net;
  PermeabilityResult k;
};

/// The committed packing with the options [fluid] makes of `clamp` (and its config's viscosity).
Measured measure(const std::string& clamp) {
  std::string config;
  const Scene scene = committed_packing(&config);
  const SceneConfig cfg =
      parse_scene_config(config, "clamp_packing.h5", {"fluid.conductance_clamp=\"" + clamp + "\""});
  Measured m{build_pore_network(mesh_frame_of(scene), network_options(cfg.fluid)), {}};
  m.k = measure_permeability(m.net);
  return m;
}

// The same packing gives both programs the same regular triangulation (the same 1729
// cells) and, throat by throat, conductances from the same formula, A_f R_h^2 / (2 mu L),
// on nearly the same geometry: unclamped, k_y agrees to 0.14% (1% asked, for the two
// programs' small differences: gouge's floor on short throats, its plate cells). The
// clamp then takes YADE's globalK = L_mean sum V_pore / (sum S_solid 8 mu) from the same
// throats, whose regions tile the same layer in both (YADE's plate facets end at the
// faces as gouge's: see yade_permeability.py); measured 0.42% apart, 1% asked. The
// throats outside [1e-4, 100] globalK go to the bounds, the same numbers in both programs
// when globalK is: on this packing of 0.07-0.13 mm grains the lower bound lifts most
// throats and multiplies YADE's k_y by 8.2, so gouge's clamped k_y must follow YADE's
// (3% asked; 0.24% measured) and not stay near the unclamped one.
TEST(ConductanceClamp, YadeClampMatchesYadeOnTheSamePacking) {
  const auto yade = yade_reference();
  ASSERT_EQ(yade.count("none"), 1u);
  ASSERT_EQ(yade.count("yade"), 1u);
  const Measured none = measure("none");
  const Measured clamped = measure("yade");
  std::printf("gouge: k_y %.4e m^2 (none), %.4e m^2 (yade: globalK %.4e m^2/(Pa s), %zu of %zu "
              "throats raised, %zu lowered); YADE: %.4e, %.4e, globalK %.4e\n",
              none.k.ky, clamped.k.ky, clamped.net.clamp.global_conductance,
              clamped.net.clamp.raised, clamped.net.throat_count(), clamped.net.clamp.lowered,
              yade.at("none").ky, yade.at("yade").ky, yade.at("yade").global_conductance);
  EXPECT_EQ(none.k.cells, yade.at("none").cells);
  EXPECT_EQ(none.net.clamp.global_conductance, 0.0); // off: nothing computed, nothing clamped
  EXPECT_EQ(none.net.clamp.raised + none.net.clamp.lowered, 0u);
  EXPECT_NEAR(none.k.ky / yade.at("none").ky, 1.0, 0.01);
  EXPECT_NEAR(clamped.net.clamp.global_conductance / yade.at("yade").global_conductance, 1.0, 0.01);
  EXPECT_NEAR(clamped.k.ky / yade.at("yade").ky, 1.0, 0.03);
  EXPECT_GT(clamped.k.ky, 5 * none.k.ky);
}

// The clamp moves a conductance only to a bound: every throat ends in [min, max] globalK,
// a throat inside keeps its unclamped conductance bit for bit, and the record counts the
// throats moved to each bound. Ratios 1e-4 and 1e-3 make both bounds bite on this
// packing, whose unclamped conductances average 4e-4 globalK.
TEST(ConductanceClamp, MovesOnlyTheThroatsOutsideTheBoundsToThem) {
  const Scene scene = committed_packing();
  NetworkOptions opt;
  const PoreNetwork plain = build_pore_network(mesh_frame_of(scene), opt);
  opt.clamp = {true, 1e-4, 1e-3};
  const PoreNetwork net = build_pore_network(mesh_frame_of(scene), opt);
  const double g = net.clamp.global_conductance;
  ASSERT_GT(g, 0.0);
  ASSERT_EQ(net.throat_count(), plain.throat_count());
  std::size_t raised = 0, lowered = 0;
  for (std::size_t t = 0; t < net.throat_count(); ++t) {
    const double k0 = plain.conductance[t];
    if (k0 < 1e-4 * g) {
      EXPECT_EQ(net.conductance[t], 1e-4 * g);
      ++raised;
    } else if (k0 > 1e-3 * g) {
      EXPECT_EQ(net.conductance[t], 1e-3 * g);
      ++lowered;
    } else {
      EXPECT_EQ(net.conductance[t], k0);
    }
  }
  EXPECT_GT(raised, 0u);
  EXPECT_GT(lowered, 0u);
  EXPECT_EQ(net.clamp.raised, raised);
  EXPECT_EQ(net.clamp.lowered, lowered);
}

// Why the clamp is off by default: a conductance has units m^3 / (Pa s), YADE's globalK
// m^2 / (Pa s). The same packing scaled by s has conductances s^3 times, globalK s^2
// times: unclamped, k_y scales as s^2 (the published model; 1e-6, round-off in the
// scaled geometry), while the clamp's lower bound rises against the conductances as
// 1 / s and lifts more throats the finer the grains, so clamped k_y / unclamped k_y grows
// as the grains shrink.
TEST(ConductanceClamp, YadeClampMakesPermeabilityDependOnGrainSize) {
  const MeshFrame base = mesh_frame_of(committed_packing());
  auto ky = [&](double scale, bool clamp) {
    MeshFrame f = base;
    for (Vec3& x : f.position)
      x *= scale;
    for (double& r : f.radius)
      r *= scale;
    f.cell_size *= scale;
    f.plate_y = {base.plate_y[kBottom] * scale, base.plate_y[kTop] * scale};
    NetworkOptions opt;
    opt.clamp.enabled = clamp;
    return measure_permeability(build_pore_network(std::move(f), opt)).ky;
  };
  const double none = ky(1, false);
  std::map<double, double> gain; // scale -> clamped / unclamped k_y
  for (double scale : {0.1, 1.0, 10.0}) {
    const double unclamped = ky(scale, false);
    EXPECT_NEAR(unclamped / (none * scale * scale), 1.0, 1e-6) << "scale " << scale;
    gain[scale] = ky(scale, true) / unclamped;
    std::printf("grains x %g: k_y %.4e m^2 unclamped, %.4e m^2 with YADE's clamp (x %.2f)\n", scale,
                unclamped, gain[scale] * unclamped, gain[scale]);
  }
  EXPECT_GT(gain[0.1], gain[1.0]);
  EXPECT_GT(gain[1.0], gain[10.0]);
  EXPECT_GE(gain[10.0], 1.0);
}

// The pfv effect builds its mesh from [fluid] (at its start and every remesh): with
// "yade" its conductances are the clamped ones, the same bits as the network built
// directly from network_options of the same parameters.
TEST(ConductanceClamp, PfvEffectTakesTheClampFromFluid) {
  const Scene scene = committed_packing();
  FluidParams fluid;
  fluid.yade_conductance_clamp = true;
  const PfvEffect effect(fluid, scene);
  const PoreNetwork direct = build_pore_network(mesh_frame_of(scene), network_options(fluid));
  EXPECT_GT(effect.network().clamp.raised, 0u);
  EXPECT_EQ(effect.network().clamp.global_conductance, direct.clamp.global_conductance);
  EXPECT_EQ(effect.network().conductance, direct.conductance);
}

} // namespace
} // namespace gouge::pfv
