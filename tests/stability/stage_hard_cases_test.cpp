// Hard cases run through the stage programs, as a user meets them (issue 7): a time step
// above the critical estimate, a run that blows up, an input with large overlaps, and
// injections with the stiffest and softest fluids and a pressure step of several MPa.
#include "io/checkpoint.hpp"
#include "io/series_csv.hpp"
#include "stage_chain.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace gouge;
using namespace gouge::testing;

namespace {

const std::string kTiny = source_path("tests/reference/tiny.toml");
const std::string kTinyCompact = source_path("tests/reference/compact.h5");

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

} // namespace

// Catches: a factor above 1 silently accepted (the run would be unstable), or the
// refusal writing a file; and forcing it being refused too.
TEST(StageHardCases, StepAboveTheCriticalEstimateIsRefusedUnlessForced) {
  const auto dir = scratch_dir("stability-unstable-step");
  const std::string out = (dir / "shear.h5").string();
  const std::string base = "--config " + kTiny + " --quiet --in " + kTinyCompact + " --out " + out;
  const RunResult refused = run_program("shear", base + " --set time.step_factor=1.5", dir);
  EXPECT_EQ(refused.exit_code, 1) << refused.output;
  EXPECT_TRUE(has(refused.output, "[time] step_factor")) << refused.output;
  EXPECT_TRUE(has(refused.output, "allow_unstable_step")) << refused.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(dir / "shear.csv"));
  const RunResult forced =
      run_program("shear",
                  base + " --set time.step_factor=1.2 --set time.allow_unstable_step=true "
                         "--set shear.max_steps=200",
                  dir);
  EXPECT_EQ(forced.exit_code, 0) << forced.output;
}

// A forced step of 6 times the estimate diverges within a few hundred steps. Catches: a
// blow-up that runs on to NaN silently, writes a bad output, or stops without saying
// where: it must exit 2, name the step and the particle, and leave a readable diagnostic
// checkpoint beside (never over) the output.
TEST(StageHardCases, BlowUpStopsWithDiagnosticNamingStepAndParticle) {
  const auto dir = scratch_dir("stability-blow-up");
  const std::string out = (dir / "shear.h5").string();
  const RunResult r =
      run_program("shear",
                  "--config " + kTiny + " --quiet --in " + kTinyCompact + " --out " + out +
                      " --set time.step_factor=6 --set time.allow_unstable_step=true"
                      " --set shear.max_steps=5000",
                  dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(has(r.output, "step ")) << r.output;
  EXPECT_TRUE(has(r.output, "particle ")) << r.output;
  EXPECT_TRUE(has(r.output, "shear-failed.h5")) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  ASSERT_TRUE(std::filesystem::exists(dir / "shear-failed.h5"));
  CheckpointInfo info;
  const Scene failed = read_checkpoint((dir / "shear-failed.h5").string(), &info, {});
  EXPECT_EQ(failed.particles.size(), 80u);
}

// Radii grown by 25% after compaction: neighbours overlap by up to a third of a radius,
// and the first step would fire them apart at hundreds of m/s. Catches: such an input
// accepted (a blow-up later, far from its cause): a one-line error naming the input,
// the pair and the key, exit 1, nothing written.
TEST(StageHardCases, LargeOverlapsAreRefusedWithAClearError) {
  const auto dir = scratch_dir("stability-overlaps");
  CheckpointInfo info;
  Scene s = read_checkpoint(kTinyCompact, &info, {});
  for (std::size_t p = 0; p < s.particles.size(); ++p) {
    s.particles.radius[p] *= 1.25;
    s.particles.mass[p] *= std::pow(1.25, 3);
    s.particles.inertia[p] *= std::pow(1.25, 5);
  }
  const std::string grown = (dir / "grown.h5").string(), out = (dir / "shear.h5").string();
  write_checkpoint(grown, s, info);
  const RunResult r =
      run_program("shear", "--config " + kTiny + " --quiet --in " + grown + " --out " + out, dir);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(has(r.output, grown)) << r.output;
  EXPECT_TRUE(has(r.output, "[time] max_overlap_ratio")) << r.output;
  EXPECT_TRUE(has(r.output, "overlaps")) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(dir / "shear.csv"));
  // The compacted input itself (overlaps of a few % of a radius) passes.
  const RunResult ok = run_program("shear",
                                   "--config " + kTiny + " --quiet --in " + kTinyCompact +
                                       " --out " + out + " --set shear.max_steps=100",
                                   dir);
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
}

namespace {

/// Runs gouge-inject on a fresh small steady state with `extra` overrides and checks the
/// time series: every value finite; the top plate never faster than the servo's cap;
/// kinetic energy below the work the imposed pressure could do in displacing the whole
/// layer's volume (P_max · V_layer: the energy the fluid can supply; a blow-up passes any
/// such bound within a few steps, and the stage loop stops any particle above 100 m/s);
/// pore pressures within [-σ_n, imposed max + σ_n] (the skeleton's deformation moves
/// them outside the imposed range, by at most the stress it carries).
void expect_bounded_injection(const std::string& name, const std::string& extra,
                              int max_steps = 3000) {
  const StageChain c = stage_chain("shear", "stability-" + name);
  const std::string out = (c.dir / "inject.h5").string();
  const RunResult r =
      run_program("inject",
                  "--config " + c.config + " --quiet --in " + c.shear + " --out " + out +
                      " --set inject.max_steps=" + std::to_string(max_steps) + " " + extra,
                  c.dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto t = read_series_csv((c.dir / "inject.csv").string());
  ASSERT_TRUE(t.has_value());
  ASSERT_GT(t->rows(), 5u);
  for (std::size_t col = 0; col < t->names.size(); ++col)
    for (double v : t->columns[col])
      ASSERT_TRUE(std::isfinite(v)) << t->names[col];
  const Scene s = read_checkpoint(out, nullptr, {});
  const double cap = 1.0, sigma_n = 5e6; // [shear_stress_servo] max_velocity, [compact]
  auto col = [&](const char* n) -> const std::vector<double>& {
    const int c = t->find(n);
    EXPECT_GE(c, 0) << "no column " << n;
    return t->columns.at(c < 0 ? 0 : c);
  };
  double imposed = 0;
  for (double p : col("imposed_pressure"))
    imposed = std::max(imposed, p);
  for (std::size_t k = 0; k < t->rows(); ++k) {
    EXPECT_LE(std::abs(col("slip_velocity")[k]), cap * (1 + 1e-9)) << "row " << k;
    EXPECT_LT(col("kinetic_energy")[k], imposed * col("thickness")[k] * s.cell.area())
        << "row " << k;
    EXPECT_LE(col("max_pore_pressure")[k], imposed + sigma_n) << "row " << k;
    EXPECT_GE(col("min_pore_pressure")[k], -sigma_n) << "row " << k;
  }
  std::printf("%s: imposed up to %.3g Pa, pore pressure in [%.3g, %.3g] Pa\n", name.c_str(),
              imposed,
              *std::min_element(col("min_pore_pressure").begin(), col("min_pore_pressure").end()),
              *std::max_element(col("max_pore_pressure").begin(), col("max_pore_pressure").end()));
}

} // namespace

// Catches: the stiff-fluid instability of an explicit or badly centred coupling (water,
// K_f = 2.2e9 Pa, diffuses across the layer in about two DEM steps) at the paper's step.
TEST(InjectHardCases, WaterAtThePaperTimeStepStaysBounded) {
  expect_bounded_injection("water",
                           "--set inject.steps_per_pressure_step=1000 "
                           "--set inject.pressure_step=2e5 --set fluid.bulk_modulus=2.2e9");
}

// Catches: a scheme that loses accuracy or stability with a fluid 2000 times softer than
// water (S_r = 0.9 with SI eq. 5: K_f about 1e6 Pa, slow diffusion, large pressure lags).
TEST(InjectHardCases, VerySoftAirWaterMixtureStaysBounded) {
  expect_bounded_injection("soft", "--set inject.steps_per_pressure_step=1000 "
                                   "--set inject.pressure_step=2e5 --set fluid.saturation=0.9");
}

// 4 MPa imposed at once (80% of σ_n) at step 1500: the seepage force fluidizes the base
// of the layer (particles at about 1 m/s) and the top plate runs to its cap.
// Catches: a pressure jump that makes the coupled step blow up instead of the physical,
// bounded runaway.
TEST(InjectHardCases, PressureStepOfSeveralMPaStaysBounded) {
  expect_bounded_injection("jump",
                           "--set inject.steps_per_pressure_step=1500 "
                           "--set inject.pressure_step=4e6 --set inject.max_pressure=1e7",
                           2999);
}
