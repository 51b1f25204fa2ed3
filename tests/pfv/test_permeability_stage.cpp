// gouge-permeability as a user runs it on a checkpoint.
#include "../support/stage_runner.hpp"
#include "io/checkpoint.hpp"
#include "packings.hpp"
#include "pfv/permeability.hpp"
#include "pfv/pore_network_builder.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace gouge::pfv {
namespace {

// The program prints "k_x k_y k_z" (m^2) and writes them to the CSV; they are
// the in-process measurement of the same packing (printed to 7 digits), with
// the config the checkpoint carries and a --set override of the viscosity.
TEST(PermeabilityStage, PrintsAndWritesTheTensorDiagonal) {
  const auto dir = gouge::testing::scratch_dir("permeability");
  const Scene s = testing::random_packing({});
  CheckpointInfo info;
  info.stage = "compact";
  std::ifstream config(gouge::testing::source_path("configs/demo.toml"));
  std::stringstream text;
  text << config.rdbuf();
  info.config_toml = text.str(); // the viscosity comes from it, with the --set below
  const std::string in = (dir / "packing.h5").string();
  write_checkpoint(in, s, info);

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
