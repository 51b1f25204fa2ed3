// The whole scene's configuration: one TOML file, every section validated at
// load (unknown sections and keys are errors), each section a struct with its
// defaults. Each key is declared once (config/keys.hpp), beside the struct of its
// section: the effects' sections beside the effect ([material] the contact law,
// [time] the time step, [plate_servo] and [shear_stress_servo] the plate control,
// [fluid] the pfv effect), the stages' sections here. Stages read the sections they need.
#pragma once

#include "config/keys.hpp"
#include "dem/linear_coulomb_contact.hpp"
#include "dem/plate_control.hpp"
#include "dem/time_step.hpp"
#include "pfv/fluid_params.hpp"

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace gouge {

/// The effects a stage's `effects` list may name: the table of effects/registry.cpp
/// (tests/config checks that the two agree).
inline constexpr const char* kEffectNames[] = {
    "contacts", "damping", "plate_servo", "plate_drive", "shear_stress_servo", "pfv", "gravity"};

struct SampleParams { // [sample], gouge-generate
  std::int64_t count = 12000;
  double diameter_min = 0.066e-3;
  double diameter_max = 0.133e-3;
  double density = 2600.0;
  double cell_x = 2.3e-3;
  double cell_z = 2.3e-3;
  std::uint64_t seed = 1;
  double initial_solid_fraction = 0.25;
};

/// The expected total volume of the spheres of [sample] (m^3), from the count and the
/// diameter range alone: what generation will allocate for, and how thick a layer makes.
double expected_solid_volume(const SampleParams& sample);

void declare_keys(Keys& k, SampleParams& p); // in scene_config.cpp: its rules need the volume

/// [material]: the contact law's parameters (dem/linear_coulomb_contact.hpp).
using MaterialParams = ContactLawParams;

struct OutputParams { // [output]
  std::int64_t csv_interval = 1000;
  double progress_interval = 2.0;
};

inline void declare_keys(Keys& k, OutputParams& p) {
  k.integer("csv_interval", p.csv_interval, "steps", {1},
            "steps between time-series rows; also the shear stage's steady-state test interval "
            "and the injection's slip-velocity interval");
  k.number("progress_interval", p.progress_interval, "s", Range::positive(),
           "wall time between progress lines");
}

struct CompactParams { // [compact], gouge-compact
  std::vector<std::string> effects{"contacts", "damping", "plate_servo"};
  double normal_stress = 5e6;
  double compaction_friction_angle_rad = 0.01745;
  double damping = 0.3;
  double stress_tolerance = 0.01;
  double unbalanced_force_tolerance = 0.01;
  std::int64_t check_interval = 200;
  std::int64_t max_steps = 2000000;
};

inline void declare_keys(Keys& k, CompactParams& p) {
  k.effects("effects", p.effects, {"contacts", "plate_servo"}, "effects of the stage");
  k.number("normal_stress", p.normal_stress, "Pa", Range::positive(),
           "target σ_n (also the servo's target in shear and injection)");
  k.renamed("friction_angle_rad");
  k.number("compaction_friction_angle_rad", p.compaction_friction_angle_rad, "rad",
           {0, M_PI / 2, false, true},
           "φ of the contacts while compacting (1°: a dense sample); shear and injection use "
           "[material] friction_angle_rad");
  k.number("damping", p.damping, "–", {0, 1, false, true}, "Cundall local damping λ");
  k.number("stress_tolerance", p.stress_tolerance, "–", {0, 1, true, true},
           "|σ_n − target| / target at equilibrium");
  k.number("unbalanced_force_tolerance", p.unbalanced_force_tolerance, "–", {0, 1, true, false},
           "mean resultant / mean contact force at equilibrium");
  k.integer("check_interval", p.check_interval, "steps", {1}, "steps between equilibrium checks");
  k.integer("max_steps", p.max_steps, "steps", {0}, "guard; 0 = no limit");
}

struct ShearParams { // [shear], gouge-shear
  std::vector<std::string> effects{"contacts", "plate_servo", "plate_drive"};
  double velocity = 0.02;
  double damping = 0.0;
  double glue_distance = 0.0;
  double max_strain = 3.0;
  double min_strain = 0.3;
  double steady_window = 0.3;
  double steady_trend_tolerance = 0.02;
  double steady_porosity_trend_tolerance = 0.005;
  double steady_band = 0.06;
  double stop_band = 0.25;
  std::int64_t checkpoint_every = 200000;
  std::int64_t max_steps = 0;
};

inline void declare_keys(Keys& k, ShearParams& p) {
  k.effects("effects", p.effects, {"contacts", "plate_drive"}, "effects of the stage");
  k.number("velocity", p.velocity, "m/s", {}, "top plate along x");
  k.number("damping", p.damping, "–", {0, 1, false, true},
           "Cundall λ, used only when `damping` is listed");
  k.number("glue_distance", p.glue_distance, "m", Range::non_negative(),
           "extra gap within which a particle is glued to a plate at shear start");
  k.number("max_strain", p.max_strain, "–", Range::positive(),
           "guard on shear strain (slip / thickness)");
  k.number("min_strain", p.min_strain, "–", Range::non_negative(),
           "no steady state is declared before this strain");
  k.number("steady_window", p.steady_window, "–", Range::positive(),
           "shear strain of the steady-state window");
  k.number("steady_trend_tolerance", p.steady_trend_tolerance, "–", Range::positive(),
           "|slope × window| of μ over the window");
  k.number("steady_porosity_trend_tolerance", p.steady_porosity_trend_tolerance, "–",
           Range::positive(), "the same for the porosity");
  k.number("steady_band", p.steady_band, "–", Range::positive(),
           "standard deviation of μ over the window must be below this");
  k.number("stop_band", p.stop_band, "–", Range::non_negative(),
           "stop on the first steady row whose μ lies within this many window standard "
           "deviations of the window mean (the injection starts from a state of mean "
           "strength, not from a swing); 0 = stop on the first steady row");
  k.integer("checkpoint_every", p.checkpoint_every, "steps", {0},
            "steps between resumable checkpoints; 0 = none");
  k.integer("max_steps", p.max_steps, "steps", {0}, "guard; 0 = no limit");
}

struct InjectParams { // [inject], gouge-inject
  std::vector<std::string> effects{"contacts", "plate_servo", "shear_stress_servo", "pfv"};
  double shear_stress_ratio = 0.8;
  double pressure_step = 1e5;
  std::int64_t steps_per_pressure_step = 3000;
  double max_pressure = 5e6;
  double damping = 0.0;
  double rupture_slip_velocity = 0.1;
  double slip_after_rupture = 0.1e-3;
  std::vector<double> snapshot_pressures{5e5};
  std::int64_t checkpoint_every = 0;
  std::int64_t max_steps = 0;
  std::string fluid_model = "pfv";
  // The relaxation before the first pressure level (dem/shear_relaxation.hpp): dry (no
  // pfv), damped, the shear servo capped at relax_max_velocity, until the interval means
  // of tau and of the plate velocity settle.
  std::int64_t relax_max_steps = 100000;
  double relax_damping = 0.3;
  double relax_tolerance = 1e-3;
  double relax_plate_velocity = 1e-4;
  std::int64_t relax_check_interval = 100;
  double relax_max_velocity = 0.1;
};

inline void declare_keys(Keys& k, InjectParams& p) {
  k.effects("effects", p.effects, {"contacts", "pfv"}, "effects of the stage");
  k.number("shear_stress_ratio", p.shear_stress_ratio, "–", {0, 10},
           "τ held at this fraction of the input's tau_ss");
  k.number("pressure_step", p.pressure_step, "Pa", Range::positive(),
           "pore-pressure increment per level");
  k.integer("steps_per_pressure_step", p.steps_per_pressure_step, "steps", {1}, "steps per level");
  k.number("max_pressure", p.max_pressure, "Pa", Range::positive(),
           "stop when the next level would pass it");
  k.number("damping", p.damping, "–", {0, 1, false, true},
           "Cundall λ, used only when `damping` is listed");
  k.number("rupture_slip_velocity", p.rupture_slip_velocity, "m/s", Range::positive(),
           "row-mean slip velocity that fires the rupture trigger");
  k.number("slip_after_rupture", p.slip_after_rupture, "m", Range::non_negative(),
           "slip run past the trigger before stopping");
  k.numbers("snapshot_pressures", p.snapshot_pressures, "Pa", Range::non_negative(),
            "creep snapshots at the end of the levels holding these pressures");
  k.integer("checkpoint_every", p.checkpoint_every, "steps", {0},
            "steps between resumable checkpoints; 0 = none");
  k.integer("max_steps", p.max_steps, "steps", {0},
            "guard on the pressure phase (counted after the relaxation); 0 = no limit");
  k.word("fluid_model", p.fluid_model, {"pfv", "drained"},
         "\"pfv\": the pore fluid (DEM-PFV); \"drained\": its drained limit, no fluid and the "
         "normal servo holding σ_n − P on the contacts (\"pfv\" is then left out of effects)");
  k.integer("relax_max_steps", p.relax_max_steps, "steps", {0},
            "the relaxation before the first pressure level: at most this many steps (then a "
            "warning, relaxation_settled = 0, and the pressure steps start anyway); 0 = no "
            "relaxation");
  k.number("relax_damping", p.relax_damping, "–", {0, 1, false, true},
           "Cundall λ while relaxing (the authors' group's value)");
  k.number("relax_tolerance", p.relax_tolerance, "–", {0, 1, true, true},
           "the relaxation ends when the mean τ of a check interval is within this fraction of "
           "the target ...");
  k.number("relax_plate_velocity", p.relax_plate_velocity, "m/s", Range::positive(),
           "... and the top plate's mean x velocity over it is below this");
  k.integer("relax_check_interval", p.relax_check_interval, "steps", {1},
            "steps per mean of that test");
  k.number("relax_max_velocity", p.relax_max_velocity, "m/s", Range::positive(),
           "the shear servo's velocity cap while relaxing (the group's 0.1 m/s)");
}

struct PostParams { // [post], gouge-post
  double slice_thickness_diameters = 15.0;
  double slice_center_z = -1.0;
  double plate_exclusion = -1.0;
  double porosity_band_exclusion = -1.0;
};

inline void declare_keys(Keys& k, PostParams& p) {
  k.number("slice_thickness_diameters", p.slice_thickness_diameters, "mean diameters",
           Range::positive(), "thickness of the vertical slice (normal to z)");
  k.number("slice_center_z", p.slice_center_z, "m", {},
           "z of the slice's centre; negative = the middle of the cell");
  k.number("plate_exclusion", p.plate_exclusion, "m", {},
           "sliding contacts closer to a plate are left out; negative = 2 mean diameters");
  k.number("porosity_band_exclusion", p.porosity_band_exclusion, "m", {},
           "the central band's porosity (every stage) leaves this much out at each plate; "
           "negative = 3 maximum diameters");
}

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

/// One section of a scene config: its name, who reads it, and its key declarations.
struct ConfigSection {
  const char* name;
  const char* read_by; ///< the stage or effect that uses it
  void (*declare)(Keys&, SceneConfig&);
};

/// The sections, in the order the reader validates them and the reference lists them.
const std::vector<ConfigSection>& config_sections();

/// Reads, applies "section.key=value" overrides, validates every section.
/// Throws UserError with a one-line message naming the file and key.
SceneConfig load_scene_config(const std::string& path, const std::vector<std::string>& overrides);
/// Same from text (tests); `file` is the name errors show.
SceneConfig parse_scene_config(const std::string& text, const std::string& file,
                               const std::vector<std::string>& overrides);

} // namespace gouge
