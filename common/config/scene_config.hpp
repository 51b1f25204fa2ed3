// The whole scene's configuration: one TOML file, every section validated at
// load (unknown sections and keys are errors), each section a struct with its
// defaults and units. Stages read the sections they need.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace gouge {

/// The sections of a scene config.
inline constexpr const char* kSectionNames[] = {
    "sample", "material", "time",   "plate_servo",        "output", "compact",
    "shear",  "fluid",    "inject", "shear_stress_servo", "post"};

/// The effects a stage's `effects` list may name: the table of effects/registry.cpp
/// (tests/config checks that the two agree).
inline constexpr const char* kEffectNames[] = {
    "contacts", "damping", "plate_servo", "plate_drive", "shear_stress_servo", "pfv", "gravity"};

struct SampleParams { // [sample], gouge-generate
  std::int64_t count = 12000;
  double diameter_min = 0.066e-3; ///< m
  double diameter_max = 0.133e-3; ///< m
  double density = 2600.0;        ///< kg/m^3
  double cell_x = 2.3e-3;         ///< m, periodic length along x
  double cell_z = 2.3e-3;         ///< m, periodic length along z
  std::uint64_t seed = 1;
  double initial_solid_fraction = 0.25; ///< solid fraction of the loose generated box
};

/// The expected total volume of the spheres of [sample] (m^3), from the count and the
/// diameter range alone: what generation will allocate for, and how thick a layer makes.
double expected_solid_volume(const SampleParams& sample);

struct MaterialParams {               // [material]
  double contact_modulus = 1e9;       ///< Pa; k_n = 2 E r1 r2 / (r1 + r2)
  double stiffness_ratio = 0.25;      ///< k_s / k_n
  double friction_angle_rad = 0.5236; ///< rad, shear and injection
};

struct TimeParams {                 // [time]
  double step_factor = 0.5;         ///< dt = f * min r sqrt(rho / E)
  bool allow_unstable_step = false; ///< accept f > 1 (above the critical estimate)
  double max_overlap_ratio = 0.2; ///< an input overlap above this × the smaller radius is refused
};

struct PlateServoParams {    // [plate_servo], vertical servo of the top plate on sigma_n
  double gain = 0.5;         ///< m/s of plate velocity per unit relative stress error
  double max_velocity = 0.5; ///< m/s, cap of the plate's vertical speed
  /// s; the integral part's time (v_I grows by gain · error · dt / integral_time each step),
  /// which takes over the velocity a dilating layer needs so that the mean σ_n error goes
  /// to zero; 0 = proportional only (dem/plate_control.hpp). 1e-4 s: damping ratio 1.6 on
  /// the paper layer at gain 1 (stiffer or thinner layers and higher gains: more damped)
  double integral_time = 1e-4;
};

struct OutputParams {               // [output]
  std::int64_t csv_interval = 1000; ///< steps between time-series rows
  double progress_interval = 2.0;   ///< s of wall time between progress lines
};

struct CompactParams { // [compact], gouge-compact
  std::vector<std::string> effects{"contacts", "damping", "plate_servo"};
  double normal_stress = 5e6;               ///< Pa, target sigma_n
  double friction_angle_rad = 0.01745;      ///< rad, small friction for a dense sample
  double damping = 0.3;                     ///< Cundall local damping coefficient
  double stress_tolerance = 0.01;           ///< |sigma_n - target| / target at equilibrium
  double unbalanced_force_tolerance = 0.01; ///< mean |resultant| / mean |contact force|
  std::int64_t check_interval = 200;        ///< steps between equilibrium checks
  std::int64_t max_steps = 2000000;         ///< guard; 0 = no limit
};

struct ShearParams { // [shear], gouge-shear
  std::vector<std::string> effects{"contacts", "plate_servo", "plate_drive"};
  double velocity = 0.02; ///< m/s, top plate along x
  double damping = 0.0;
  double glue_distance = 0.0;           ///< m, extra gap within which a particle is glued
  double max_strain = 3.0;              ///< guard on shear strain (slip / thickness)
  double min_strain = 0.3;              ///< no steady state is declared before this strain
  double steady_window = 0.3;           ///< shear strain of the steady-state window
  double steady_trend_tolerance = 0.02; ///< |slope * window| of mu over the window
  double steady_porosity_trend_tolerance = 0.005; ///< same for porosity
  double steady_band = 0.06;                      ///< std of mu over the window must be below this
  std::int64_t checkpoint_every = 200000;         ///< steps between resumable checkpoints; 0 = none
  std::int64_t max_steps = 0;
};

struct FluidParams {                   // [fluid], the pfv effect
  double viscosity = 1e-3;             ///< Pa s
  double bulk_modulus = 2.2e9;         ///< Pa, K_w
  double saturation = 1.0;             ///< S_r; below 1 uses SI eq. 5
  double air_bulk_modulus = 1.0e5;     ///< Pa, K_a
  std::int64_t remesh_interval = 1000; ///< steps between pore-mesh rebuilds
  double remesh_strain_tolerance =
      0.05; ///< remesh early when a cell's volume changed by this fraction
  /// Steps from a remesh trigger (the snapshot of the packing the new mesh is built from)
  /// to the switch to the new mesh; 0: build and switch at the trigger. Above 0 the mesh
  /// and its factor are built on a second thread meanwhile (docs/design.md §2.4).
  std::int64_t remesh_lag = 0;
  std::int64_t solve_interval = 1;  ///< DEM steps per fluid step
  double min_fluid_fraction = 0.01; ///< floor of V_f / V_tet
  bool viscous_shear = false;       ///< add the viscous shear force (SI eq. 9, third term)
  /// Pressure solve ([fluid].solve_precision): false ("double") = one
  /// double-precision substitution per fluid step; true ("mixed") = refinement
  /// from the previous pressures by a single-precision copy of the factor until
  /// the componentwise backward error is at most solve_tolerance.
  bool mixed_precision_solve = true;
  double solve_tolerance = 1e-8; ///< componentwise backward error of the mixed solve
  /// [fluid].conductance_clamp: false ("none", the published model) or true ("yade":
  /// YADE's clampKValues, every throat conductance into [min, max] ratio x globalK).
  bool yade_conductance_clamp = false;
  double conductance_clamp_min_ratio = 1e-4; ///< YADE's minKdivKmean
  double conductance_clamp_max_ratio = 100;  ///< YADE's maxKdivKmean
};

struct ShearStressServoParams { // [shear_stress_servo], PI servo of the top plate's x velocity
  double gain = 2.0;            ///< m/s of plate velocity per unit relative stress error
  double integral_time = 6e-5;  ///< s, integral time of the servo
  double max_velocity = 1.0;    ///< m/s, cap: a rupture shows as the plate running to it
};

struct InjectParams { // [inject], gouge-inject
  std::vector<std::string> effects{"contacts", "plate_servo", "shear_stress_servo", "pfv"};
  double shear_stress_ratio = 0.8; ///< tau held at this fraction of tau_ss
  double pressure_step = 1e5;      ///< Pa
  std::int64_t steps_per_pressure_step = 3000;
  double max_pressure = 5e6; ///< Pa, stop when reached
  double damping = 0.0;
  double rupture_slip_velocity =
      0.1; ///< m/s, row-mean slip velocity that fires the rupture trigger
  double slip_after_rupture = 0.1e-3;          ///< m, run this much slip past the trigger
  std::vector<double> snapshot_pressures{5e5}; ///< Pa, creep snapshots (end of these levels)
  std::int64_t checkpoint_every = 0;
  std::int64_t max_steps = 0; ///< steps of the pressure phase (after the relaxation); 0 = none
  /// "pfv": the pore fluid (DEM-PFV); "drained": its drained limit, no fluid and the
  /// normal servo holding σ_n − P on the contacts ("pfv" is then left out of effects).
  std::string fluid_model = "pfv";
  // The relaxation before the first pressure level (dem/shear_relaxation.hpp): dry (no
  // pfv), damped, the shear servo capped at relax_max_velocity, until the interval means
  // of tau and of the plate velocity settle.
  std::int64_t relax_max_steps = 100000;   ///< steps; 0 = no relaxation (pressure from step 1)
  double relax_damping = 0.3;              ///< Cundall lambda while relaxing
  double relax_tolerance = 1e-3;           ///< |<tau> - tau_target| / tau_target to end it
  double relax_plate_velocity = 1e-4;      ///< m/s, |<v_x>| of the top plate to end it
  std::int64_t relax_check_interval = 100; ///< steps per mean of the end test
  double relax_max_velocity = 0.1;         ///< m/s, the shear servo's cap while relaxing
};

struct PostParams {                        // [post], gouge-post
  double slice_thickness_diameters = 15.0; ///< slice thickness in mean diameters
  double slice_center_z = -1.0;            ///< m; negative = the middle of the cell
  double plate_exclusion = -1.0;           ///< m; sliding contacts closer to a plate are left out;
                                           ///< negative = 2 mean diameters
  double porosity_band_exclusion = -1.0;   ///< m; central-band porosity leaves this much out
                                           ///< at each plate; negative = 3 max diameters
};

struct SceneConfig {
  std::string file;                   ///< path as given
  std::string text;                   ///< the file verbatim
  std::vector<std::string> overrides; ///< --set arguments, in order
  std::string sha256;                 ///< of text + overrides

  SampleParams sample;
  MaterialParams material;
  TimeParams time;
  PlateServoParams plate_servo;
  OutputParams output;
  CompactParams compact;
  ShearParams shear;
  FluidParams fluid;
  ShearStressServoParams shear_stress_servo;
  InjectParams inject;
  PostParams post;
};

/// Reads, applies "section.key=value" overrides, validates every section.
/// Throws UserError with a one-line message naming the file and key.
SceneConfig load_scene_config(const std::string& path, const std::vector<std::string>& overrides);
/// Same from text (tests); `file` is the name errors show.
SceneConfig parse_scene_config(const std::string& text, const std::string& file,
                               const std::vector<std::string>& overrides);

} // namespace gouge
