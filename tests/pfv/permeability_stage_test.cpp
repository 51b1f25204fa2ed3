// gouge-permeability as a user runs it on a checkpoint.
#include "../support/stage_runner.hpp"
#include "config/scene_config.hpp"
#include "io/checkpoint.hpp"
#include "packings.hpp"
#include "pfv/permeability.hpp"
#include "pfv/pore_network_builder.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace gouge::pfv {
namespace {

std::string demo_config_text() {
  std::ifstream config(gouge::testing::source_path("configs/demo.toml"));
  std::stringstream text;
  text << config.rdbuf();
  return text.str();
}

/// `s` as a compacted checkpoint carrying configs/demo.toml (whose viscosity the program
/// uses unless --config or --set say otherwise); returns its path.
std::string write_compacted(const std::filesystem::path& dir, const Scene& s) {
  CheckpointInfo info;
  info.stage = "compact";
  info.config_toml = demo_config_text();
  const std::string in = (dir / "packing.h5").string();
  write_checkpoint(in, s, info);
  return in;
}

// The program prints "k_x k_y k_z" (m^2) and writes them to the CSV; they are
// the in-process measurement of the same packing (printed to 7 digits), with
// the config the checkpoint carries and a --set override of the viscosity.
TEST(PermeabilityStage, PrintsAndWritesTheTensorDiagonal) {
  const auto dir = gouge::testing::scratch_dir("permeability");
  const Scene s = testing::random_packing({});
  const std::string in = write_compacted(dir, s); // the viscosity from demo.toml, --set below

  const auto r = gouge::testing::run_program(
      "permeability",
      "--in " + in + " --out " + (dir / "k.csv").string() + " --set fluid.viscosity=2e-3", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // stdout's line, among the progress lines on stderr.
  double kx = 0, ky = 0, kz = 0;
  std::istringstream lines(r.output);
  for (std::string l; std::getline(lines, l);) {
    std::istringstream line(l);
    if (line >> kx >> ky >> kz) break;
  }

  MeshFrame f;
  f.position = s.particles.position;
  f.radius = s.particles.radius;
  f.cell_size = s.cell.size;
  f.plate_y = {s.plates[kBottom].position.y(), s.plates[kTop].position.y()};
  const PermeabilityResult expected = measure_permeability(build_pore_network(f, {2e-3}));
  EXPECT_NEAR(kx / expected.kx, 1.0, 1e-6);
  EXPECT_NEAR(ky / expected.ky, 1.0, 1e-6);
  EXPECT_NEAR(kz / expected.kz, 1.0, 1e-6);

  std::ifstream csv(dir / "k.csv");
  std::string header, values;
  std::getline(csv, header);
  std::getline(csv, values);
  EXPECT_EQ(header.rfind("k_x [m^2],k_y [m^2],k_z [m^2]", 0), 0u) << header;
  EXPECT_NEAR(std::stod(values) / expected.kx, 1.0, 1e-8);
  EXPECT_FALSE(std::filesystem::exists(dir / "k-profile.csv")); // only with --slabs
}

// --slabs N writes the profile beside the CSV: a header and N rows, bottom to top, each
// with the slab's bounds and the in-process profile's k_x (the CSV has 17 digits).
TEST(PermeabilityStage, SlabsWriteTheProfileBesideTheCsv) {
  const auto dir = gouge::testing::scratch_dir("permeability-profile");
  const Scene s = testing::random_packing({});
  const std::string in = write_compacted(dir, s);
  const auto r = gouge::testing::run_program(
      "permeability", "--in " + in + " --out " + (dir / "k.csv").string() + " --slabs 3", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("profile in 3 slabs"), std::string::npos) << r.output;

  const PermeabilityResult expected = measure_permeability(
      build_pore_network(mesh_frame_of(s),
                         {parse_scene_config(demo_config_text(), "demo.toml", {}).fluid.viscosity}),
      3);
  std::ifstream csv(dir / "k-profile.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("slab [1],y_low [m],y_high [m]", 0), 0u) << header;
  int rows = 0;
  for (std::string line; std::getline(csv, line); ++rows) {
    ASSERT_LT(rows, 3) << line;
    std::vector<double> v;
    std::stringstream fields(line);
    for (std::string x; std::getline(fields, x, ',');)
      v.push_back(std::stod(x));
    ASSERT_EQ(v.size(), 8u) << line;
    EXPECT_EQ(v[0], rows);
    EXPECT_NEAR(v[1], expected.profile[rows].y_low, 1e-12); // m
    EXPECT_NEAR(v[5] / expected.profile[rows].kx, 1.0, 1e-8);
  }
  EXPECT_EQ(rows, 3);
}

// A missing input is a user error (exit 1) naming the file, and nothing is written.
TEST(PermeabilityStage, MissingInputIsAUserError) {
  const auto dir = gouge::testing::scratch_dir("permeability-missing");
  const auto r = gouge::testing::run_program(
      "permeability", "--in " + (dir / "nope.h5").string() + " --out " + (dir / "k.csv").string(),
      dir);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("nope.h5"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "k.csv"));
}

} // namespace
} // namespace gouge::pfv
