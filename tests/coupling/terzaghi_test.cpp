// Coupling check of DEM-PFV (issue 5, must-show 1): Terzaghi's consolidation.
//
// A column of spheres between two plates (periodic in x and z) carries σ0 with
// the fluid at rest (P = 0). At t = 0 the target of the top plate's servo
// steps to σ0 + Δσ. The top is drained (P = 0 imposed on the cells touching
// the top plate, as behind a porous stone), the bottom is impervious. The
// fluid first carries the increment (Skempton's B close to 1 for a stiff
// fluid), then drains through the top while the skeleton takes the load over.
//
// The law (one-dimensional consolidation, incompressible grains):
//   ∂p/∂t = c_v ∂²p/∂y²,  c_v = k / (μ (1/M + n/K_f)),  p(y, 0) = p0 = B Δσ,
//   B = 1 / (1 + n M / K_f),
// which is Terzaghi's c_v = k M / μ when the fluid is incompressible; with
// water here n M / K_f ≈ 0.06, so the fluid's compressibility is kept in c_v
// (the series with c_v = k M / μ is printed next to it). With H the drainage
// length (the gap: one drained face), T = c_v t / H², the mean excess pressure
// decays as p̄(t) / p0 = 1 - U(T), U(T) = 1 - Σ_m (2 / M_m²) exp(-M_m² T),
// M_m = π (2m + 1) / 2.
//
// What is measured, on one packing (600 spheres, a column ~18 mean diameters
// tall; gouge-generate + gouge-compact as a user would run them):
//  - k: k_y of the PFV network of the packing (pfv::measure_permeability, as
//    gouge-permeability does): steady flow between the plates, the cells
//    touching each plate imposed, k_y = Q μ H / (A ΔP) with H the gap. The
//    imposed cells are a layer of thickness δ (~ a radius) at each plate, so
//    this k is the core's times H / (H - 2δ); the consolidation runs in
//    H - δ, and T computed with this k and H is the core's T to O((δ/H)²).
//  - M: the same packing dry (no fluid), the servo target stepped from σ0 to
//    σ0 + Δσ, settled with local damping: M = Δσ / (ΔH / H).
//  - n: the fluid porosity of the network's cells (Σ V_f / Σ V_cell).
//  - p̄(t): the mean over the cells of unknown pressure (weighted by V_f), i.e.
//    the Terzaghi domain without the imposed cells at the drain.
//  - p0: the pressure on the impervious bottom plate (its fluid force / area)
//    averaged over 0.03 < T < 0.05, after the load step's ringing and while
//    the drainage has not reached it (Terzaghi: p(bottom) / p0 > 0.997 for T <
//    0.05). B = p0 / Δσ is checked against 1 / (1 + n M / K_f).
//  - t = 0: the step at which the servo target is raised. The servo (gain
//    10 m/s, cap 10 m/s) takes 80% of the increment within 10 steps and 95% in
//    ~80 (T ≈ 0.003, the column's undrained wave down and back); it then lags
//    the settlement rate by v / gain, under 1% of Δσ at T = 0.05.
//
// Settings: μ = 0.5 Pa s (500 × water) so that H² / c_v ≈ 26000 DEM steps:
// T = 0.05 is ~1300 steps, ten periods of the column's undrained vibration
// (~140 steps, below 1% by T ≈ 0.025), and the servo's response to the drained
// layer (H σ / (M gain) ≈ 100 steps) is fast. K_f is water's, the remesh
// policy [fluid]'s default (pressures carried across ~14 remeshes). Friction
// is the material's (30°). No damping in the coupled run (as in gouge-inject):
// the consolidation is quasi-static, every particle's net force is ~0, so
// local damping could only act on the ringing after the load step (λ = 0.1
// gives the same p̄ to 0.1% at T = 0.05).
//
// Tolerance: U within 10% of the series at T = 0.05, 0.2 and 0.5 (the issue's
// criterion); B within 5% of its prediction. Measured (seed 7, the test's):
// U within 3.8%, 1.1%, 0.2%, B 0.932 vs 0.941; over seeds 1-3 the worst U is
// 6.4% off at T = 0.05, 3.2% at 0.2, 1.9% at 0.5, B always ~1% low. What is
// left is the scatter of a column 18 grains tall with looser, softer layers at
// the plates (presumably why the settlement runs ahead of the pressure decay
// early on), and the servo lag. The test fails when the fluid forces are not applied (the
// skeleton takes the load at once and squeezes the fluid: B = 4.7), when K_f
// is half what it should be (B = 0.885 vs 0.941; twice as stiff is within
// tolerance, B → 1), or when c_v is off by more than ~20-30% (U).
#include "../support/stage_runner.hpp"
#include "config/scene_config.hpp"
#include "consolidation.hpp"
#include "dem/contact_effect.hpp"
#include "dem/local_damping.hpp"
#include "dem/plate_control.hpp"
#include "dem/time_step.hpp"
#include "effects/simulation.hpp"
#include "io/checkpoint.hpp"
#include "pfv/permeability.hpp"
#include "pfv/pfv_effect.hpp"

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>

using namespace gouge;
using namespace gouge::testing;

namespace {

const std::string kConfig = source_path("configs/test_small.toml");
// A column ~18 mean diameters tall in the narrowest cell the generator allows (4 d_max).
const std::vector<std::string> kSample = {"sample.count=600", "sample.cell_x=0.54e-3",
                                          "sample.cell_z=0.54e-3"};
constexpr double kLoadStep = 1e6;  // Pa, Δσ on σ0 = [compact] normal_stress (5 MPa)
constexpr double kViscosity = 0.5; // Pa s
constexpr double kServoGain = 10;  // m/s per unit relative stress error
constexpr double kServoCap = 10;   // m/s
constexpr int kSettleSteps = 2000; // at σ0 with the material's friction, damped
constexpr int kDrySteps = 4000;    // dry load step for M, damped (settles in ~1000)
constexpr double kPrepDamping = 0.3;

struct Timer {
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
};

/// gouge-generate + gouge-compact on the test scene with kSample.
Scene compacted_column(const std::filesystem::path& dir) {
  std::string set;
  for (const auto& s : kSample)
    set += " --set " + s;
  const auto gen = (dir / "generate.h5").string(), comp = (dir / "compact.h5").string();
  RunResult r = run_program("generate", "--config " + kConfig + " --out " + gen + set, dir);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  r = run_program("compact",
                  "--config " + kConfig + " --in " + gen + " --out " + comp + set +
                      " --quiet --threads 1",
                  dir);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  CheckpointInfo info;
  return read_checkpoint(comp, &info, {"compact"});
}

/// Contacts with the material's law, then the vertical servo; local damping when λ > 0.
std::vector<std::unique_ptr<Effect>> dry_effects(const SceneConfig& cfg, const Scene& s,
                                                 double target, double damping) {
  ContactEffectParams cp;
  cp.law.contact_modulus = cfg.material.contact_modulus;
  cp.law.stiffness_ratio = cfg.material.stiffness_ratio;
  cp.law.friction_angle_rad = cfg.material.friction_angle_rad;
  std::vector<std::unique_ptr<Effect>> e;
  e.push_back(std::make_unique<ContactEffect>(cp, s));
  e.push_back(std::make_unique<NormalStressServo>(
      NormalStressServoParams{target, kServoGain, kServoCap}, s));
  if (damping > 0) e.push_back(std::make_unique<LocalDamping>(LocalDampingParams{damping}));
  return e;
}

void run(Scene& s, std::vector<std::unique_ptr<Effect>> effects, int steps) {
  Simulation sim(s, std::move(effects));
  for (int i = 0; i < steps; ++i)
    sim.step();
}

/// Mean pressure of the cells whose pressure is solved for (not imposed at the top), by V_f.
double mean_unknown_pressure(const pfv::PfvEffect& fluid) {
  const auto& net = fluid.network();
  const auto p = fluid.pressure();
  double w = 0, v = 0;
  for (std::size_t c = 0; c < p.size(); ++c)
    if (!net.touches_plate(c, kTop)) {
      w += p[c] * net.fluid_volume[c];
      v += net.fluid_volume[c];
    }
  return w / v;
}

struct Sample {
  double time_factor = 0; ///< target T
  int step = -1;          ///< coupled step at which it was taken
  double mean_pressure = 0, settlement = 0, plate_stress = 0;
};

} // namespace

TEST(Terzaghi, ConsolidationFollowsTheSeriesSolution) {
  const Timer wall;
  const SceneConfig cfg = load_scene_config(kConfig, kSample);
  const auto dir = scratch_dir("terzaghi");
  Scene base = compacted_column(dir);
  ASSERT_FALSE(::testing::Test::HasFailure());
  base.clock.dt = choose_time_step(base.particles, cfg.material.contact_modulus,
                                   cfg.time.step_factor, false, cfg.file);
  const double dt = base.clock.dt;
  const double s0 = cfg.compact.normal_stress, s1 = s0 + kLoadStep;
  const double t_packing = wall.seconds();

  // The start state of both runs: equilibrium at σ0 with the material's friction.
  run(base, dry_effects(cfg, base, s0, kPrepDamping), kSettleSteps);
  const double h = base.gap();

  // M: the same load step on the dry packing.
  double modulus = 0;
  {
    Scene dry = base;
    Simulation sim(dry, dry_effects(cfg, dry, s1, kPrepDamping));
    double settlement_before = 0;
    for (int i = 1; i <= kDrySteps; ++i) {
      sim.step();
      if (i == kDrySteps - 1000) settlement_before = h - dry.gap();
    }
    const double settlement = h - dry.gap();
    modulus = kLoadStep / (settlement / h);
    std::printf("dry load step %.3g -> %.3g Pa: settlement %.5e m (%.2e m in the last 1000 "
                "steps), sigma %.5g Pa\n",
                s0, s1, settlement, settlement - settlement_before, top_plate_normal_stress(dry));
    EXPECT_LT(std::abs(settlement - settlement_before), 1e-3 * settlement) << "not settled";
    EXPECT_NEAR(top_plate_normal_stress(dry), s1, 1e-3 * kLoadStep);
  }
  const double t_dry = wall.seconds();

  // The coupled run from the same state, fluid at rest.
  Scene s = base;
  FluidParams fp = cfg.fluid;
  fp.viscosity = kViscosity;
  auto effects = dry_effects(cfg, s, s1, 0.0);
  auto fluid_effect = std::make_unique<pfv::PfvEffect>(fp, s);
  pfv::PfvEffect& fluid = *fluid_effect;
  fluid.set_plate_pressure(kTop, 0.0);
  fluid.set_no_flux(kBottom);
  effects.insert(effects.begin() + 1, std::move(fluid_effect)); // contacts, pfv, servo

  const pfv::PermeabilityResult perm = pfv::measure_permeability(fluid.network());
  const double k = perm.ky, n = perm.fluid_porosity, kf = fluid.bulk_modulus();
  const double b_expected = 1 / (1 + n * modulus / kf);
  const double cv_terzaghi = k * modulus / kViscosity;
  const double cv = k / (kViscosity * (1 / modulus + n / kf));
  const double steps_per_unit_t = h * h / cv / dt;
  double d_mean = 0;
  for (double r : s.particles.radius)
    d_mean += 2 * r / s.particles.size();
  std::printf("column: %zu spheres, H = %.4e m = %.1f mean diameters, L = %.3e m, porosity %.4f, "
              "%zu pore cells\n",
              s.particles.size(), h, h / d_mean, s.cell.size.x(), perm.porosity, perm.cells);
  std::printf("k_y = %.4e m^2 (k_x %.3e, k_z %.3e), M = %.4e Pa, n = %.4f, K_f = %.3g Pa, mu = "
              "%.3g Pa s\n",
              k, perm.kx, perm.kz, modulus, n, kf, kViscosity);
  std::printf("c_v = k/(mu (1/M + n/K_f)) = %.4e m^2/s (k M / mu = %.4e), H^2/c_v = %.4e s = %.0f "
              "steps of %.3e s; B expected %.4f\n",
              cv, cv_terzaghi, h * h / cv, steps_per_unit_t, dt, b_expected);
  ASSERT_GT(k, 0);
  ASSERT_GT(modulus, 0);

  std::array<Sample, 3> samples{Sample{0.05}, Sample{0.2}, Sample{0.5}};
  const int total = static_cast<int>(std::ceil(samples.back().time_factor * steps_per_unit_t));
  double bottom_sum = 0;
  int bottom_count = 0, carried_step = -1;
  {
    Simulation sim(s, std::move(effects)); // the servo target is σ0 + Δσ from here: t = 0
    for (int step = 0; step <= total; ++step) {
      sim.step(); // the fluid step inside solved for the positions at t = step dt
      const double tf = step / steps_per_unit_t;
      if (carried_step < 0 && top_plate_normal_stress(s) >= s0 + 0.95 * kLoadStep)
        carried_step = step;
      if (tf >= 0.03 && tf < 0.05) {
        bottom_sum += -fluid.plate_forces()[kBottom].y() / s.cell.area();
        ++bottom_count;
      }
      for (Sample& m : samples)
        if (m.step < 0 && tf >= m.time_factor) {
          m.step = step;
          m.mean_pressure = mean_unknown_pressure(fluid);
          m.settlement = h - s.gap();
          m.plate_stress = top_plate_normal_stress(s);
        }
    }
  }
  const double p0 = bottom_sum / bottom_count;
  const double b = p0 / kLoadStep;
  std::printf("load carried (95%%) at step %d (T = %.2e); p0 = %.5e Pa (bottom, 0.03 < T < 0.05): "
              "B = %.4f (expected %.4f); %lld remeshes\n",
              carried_step, carried_step / steps_per_unit_t, p0, b, b_expected,
              static_cast<long long>(fluid.timings().remeshes));
  EXPECT_GE(carried_step, 0);
  EXPECT_LT(carried_step / steps_per_unit_t, 0.005) << "the servo is slow next to consolidation";
  EXPECT_NEAR(b / b_expected, 1.0, 0.05);
  EXPECT_GT(b, 0.85);

  const double dry_settlement = kLoadStep / modulus * h;
  std::printf("     T   step   p_mean/p0   U      U series   U series(c_v = kM/mu)   U settlement  "
              "sigma - target\n");
  for (const Sample& m : samples) {
    const double u = 1 - m.mean_pressure / p0;
    const double u_series = terzaghi_degree_of_consolidation(m.time_factor);
    const double u_plain =
        terzaghi_degree_of_consolidation(m.time_factor * cv_terzaghi / cv); // same t
    std::printf("  %5.3f %6d   %.4f    %.4f  %.4f     %.4f                  %.4f        %+.3g Pa\n",
                m.time_factor, m.step, m.mean_pressure / p0, u, u_series, u_plain,
                m.settlement / dry_settlement, m.plate_stress - s1);
    EXPECT_NEAR(u / u_series, 1.0, 0.10) << "at T = " << m.time_factor;
  }
  std::printf("wall time: packing %.1f s, settle + dry %.1f s, coupled %d steps %.1f s\n",
              t_packing, t_dry - t_packing, total + 1, wall.seconds() - t_dry);
}
