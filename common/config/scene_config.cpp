#include "config/scene_config.hpp"

#include "config/table_reader.hpp"
#include "core/errors.hpp"
#include "core/sha256.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>
#include <toml++/toml.h>

namespace gouge {

namespace {} // namespace

double expected_solid_volume(const SampleParams& p) {
  // Diameters uniform in [d0, d1]: the mean sphere volume is pi/6 E[d^3], and
  // E[d^3] = (d1^4 - d0^4) / (4 (d1 - d0)).
  const double d0 = p.diameter_min, d1 = p.diameter_max;
  const double mean_d3 =
      d1 > d0 ? (std::pow(d1, 4) - std::pow(d0, 4)) / (4 * (d1 - d0)) : d1 * d1 * d1;
  return double(p.count) * M_PI / 6 * mean_d3;
}

namespace {

const toml::table* section(const toml::table& root, const std::string& name) {
  return root.get_as<toml::table>(name);
}

void read_sample(TableReader r, SampleParams& p) {
  // The size of the sample is what a scene is about: no silent default.
  for (const char* key : {"count", "cell_x", "cell_z"})
    if (!r.has(key)) r.fail(key, "is required");
  p.count = r.integer("count", p.count, 2, 10'000'000);
  p.diameter_min = r.number("diameter_min", p.diameter_min, Range::positive());
  p.diameter_max = r.number("diameter_max", p.diameter_max, Range::positive());
  if (p.diameter_max < p.diameter_min) r.fail("diameter_max", "must be >= diameter_min");
  p.density = r.number("density", p.density, Range::positive());
  p.cell_x = r.number("cell_x", p.cell_x, Range::positive());
  p.cell_z = r.number("cell_z", p.cell_z, Range::positive());
  if (p.cell_x < 4 * p.diameter_max) r.fail("cell_x", "must be at least 4 diameter_max");
  if (p.cell_z < 4 * p.diameter_max) r.fail("cell_z", "must be at least 4 diameter_max");
  p.seed = static_cast<std::uint64_t>(r.integer("seed", static_cast<std::int64_t>(p.seed), 0));
  p.initial_solid_fraction =
      r.number("initial_solid_fraction", p.initial_solid_fraction, {0.01, 0.35, false, false});
  r.finish();
  // Compaction cannot pack spheres denser than random close packing (solid fraction 0.64):
  // a sample that would not fill one largest diameter between the plates even then is
  // crushed by them (the stage after compaction finds the plates overlapping the spheres).
  const double thickness = expected_solid_volume(p) / (0.64 * p.cell_x * p.cell_z);
  if (thickness < p.diameter_max) {
    std::ostringstream s;
    s << "is too small for the cell: " << p.count << " spheres make a layer of about " << thickness
      << " m at most, under one diameter_max (" << p.diameter_max
      << " m); raise count or shrink cell_x and cell_z";
    r.fail("count", s.str());
  }
}

void read_material(TableReader r, MaterialParams& p) {
  p.contact_modulus = r.number("contact_modulus", p.contact_modulus, Range::positive());
  p.stiffness_ratio = r.number("stiffness_ratio", p.stiffness_ratio, Range::non_negative());
  p.friction_angle_rad =
      r.number("friction_angle_rad", p.friction_angle_rad, {0, M_PI / 2, false, true});
  r.finish();
}

void read_time(TableReader r, TimeParams& p) {
  p.step_factor = r.number("step_factor", p.step_factor, Range::positive());
  p.allow_unstable_step = r.boolean("allow_unstable_step", p.allow_unstable_step);
  p.max_overlap_ratio = r.number("max_overlap_ratio", p.max_overlap_ratio, Range::positive());
  if (p.step_factor > 1.0 && !p.allow_unstable_step)
    r.fail("step_factor", "is above the critical estimate (1.0); set [time] "
                          "allow_unstable_step = true to force it");
  r.finish();
}

void read_plate_servo(TableReader r, PlateServoParams& p) {
  p.gain = r.number("gain", p.gain, Range::positive());
  p.max_velocity = r.number("max_velocity", p.max_velocity, Range::positive());
  p.integral_time = r.number("integral_time", p.integral_time, Range::non_negative());
  r.finish();
}

void read_output(TableReader r, OutputParams& p) {
  p.csv_interval = r.integer("csv_interval", p.csv_interval, 1);
  p.progress_interval = r.number("progress_interval", p.progress_interval, Range::positive());
  r.finish();
}

/// A stage's effects list: known names (those of effects/registry.cpp), each once, and
/// the ones without which the stage cannot reach its goal (it would idle to max_steps).
std::vector<std::string> read_effects(TableReader& r, const std::vector<std::string>& fallback,
                                      const std::vector<std::string>& required) {
  const std::vector<std::string> names = r.strings("effects", fallback);
  std::string known;
  for (const char* n : kEffectNames)
    known += (known.empty() ? "" : ", ") + std::string(n);
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (std::find(std::begin(kEffectNames), std::end(kEffectNames), names[k]) ==
        std::end(kEffectNames))
      r.fail("effects", "unknown effect \"" + names[k] + "\" (known: " + known + ")");
    if (std::find(names.begin(), names.begin() + k, names[k]) != names.begin() + k)
      r.fail("effects", "\"" + names[k] + "\" is listed twice");
  }
  for (const std::string& need : required)
    if (std::find(names.begin(), names.end(), need) == names.end())
      r.fail("effects", "must list \"" + need + "\" (without it the stage cannot reach its goal)");
  return names;
}

void read_compact(TableReader r, CompactParams& p) {
  p.effects = read_effects(r, p.effects, {"contacts", "plate_servo"});
  p.normal_stress = r.number("normal_stress", p.normal_stress, Range::positive());
  p.friction_angle_rad =
      r.number("friction_angle_rad", p.friction_angle_rad, {0, M_PI / 2, false, true});
  p.damping = r.number("damping", p.damping, {0, 1, false, true});
  p.stress_tolerance = r.number("stress_tolerance", p.stress_tolerance, {0, 1, true, true});
  p.unbalanced_force_tolerance =
      r.number("unbalanced_force_tolerance", p.unbalanced_force_tolerance, {0, 1, true, false});
  p.check_interval = r.integer("check_interval", p.check_interval, 1);
  p.max_steps = r.integer("max_steps", p.max_steps, 0);
  r.finish();
}

void read_shear(TableReader r, ShearParams& p) {
  p.effects = read_effects(r, p.effects, {"contacts", "plate_drive"});
  p.velocity = r.number("velocity", p.velocity);
  p.damping = r.number("damping", p.damping, {0, 1, false, true});
  p.glue_distance = r.number("glue_distance", p.glue_distance, Range::non_negative());
  p.max_strain = r.number("max_strain", p.max_strain, Range::positive());
  p.min_strain = r.number("min_strain", p.min_strain, Range::non_negative());
  p.steady_window = r.number("steady_window", p.steady_window, Range::positive());
  p.steady_trend_tolerance =
      r.number("steady_trend_tolerance", p.steady_trend_tolerance, Range::positive());
  p.steady_porosity_trend_tolerance = r.number(
      "steady_porosity_trend_tolerance", p.steady_porosity_trend_tolerance, Range::positive());
  p.steady_band = r.number("steady_band", p.steady_band, Range::positive());
  p.checkpoint_every = r.integer("checkpoint_every", p.checkpoint_every, 0);
  p.max_steps = r.integer("max_steps", p.max_steps, 0);
  r.finish();
}

void read_fluid(TableReader r, FluidParams& p) {
  p.viscosity = r.number("viscosity", p.viscosity, Range::positive());
  p.bulk_modulus = r.number("bulk_modulus", p.bulk_modulus, Range::positive());
  p.saturation = r.number("saturation", p.saturation, {0, 1, true, false});
  p.air_bulk_modulus = r.number("air_bulk_modulus", p.air_bulk_modulus, Range::positive());
  p.remesh_interval = r.integer("remesh_interval", p.remesh_interval, 1);
  p.remesh_strain_tolerance =
      r.number("remesh_strain_tolerance", p.remesh_strain_tolerance, Range::positive());
  p.remesh_lag = r.integer("remesh_lag", p.remesh_lag, 0);
  p.solve_interval = r.integer("solve_interval", p.solve_interval, 1);
  p.min_fluid_fraction = r.number("min_fluid_fraction", p.min_fluid_fraction, {0, 1, true, true});
  p.viscous_shear = r.boolean("viscous_shear", p.viscous_shear);
  const std::string precision =
      r.string("solve_precision", p.mixed_precision_solve ? "mixed" : "double");
  if (precision != "double" && precision != "mixed")
    r.fail("solve_precision", "must be \"double\" or \"mixed\", not \"" + precision + "\"");
  p.mixed_precision_solve = precision == "mixed";
  p.solve_tolerance = r.number("solve_tolerance", p.solve_tolerance, {0, 1e-6, false, true});
  const std::string clamp =
      r.string("conductance_clamp", p.yade_conductance_clamp ? "yade" : "none");
  if (clamp != "none" && clamp != "yade")
    r.fail("conductance_clamp", "must be \"none\" or \"yade\", not \"" + clamp + "\"");
  p.yade_conductance_clamp = clamp == "yade";
  p.conductance_clamp_min_ratio =
      r.number("conductance_clamp_min_ratio", p.conductance_clamp_min_ratio, Range::non_negative());
  p.conductance_clamp_max_ratio =
      r.number("conductance_clamp_max_ratio", p.conductance_clamp_max_ratio, Range::positive());
  if (p.conductance_clamp_max_ratio < p.conductance_clamp_min_ratio)
    r.fail("conductance_clamp_max_ratio", "must be >= conductance_clamp_min_ratio");
  r.finish();
}

void read_shear_stress_servo(TableReader r, ShearStressServoParams& p) {
  p.gain = r.number("gain", p.gain, Range::positive());
  p.integral_time = r.number("integral_time", p.integral_time, Range::positive());
  p.max_velocity = r.number("max_velocity", p.max_velocity, Range::positive());
  r.finish();
}

void read_inject(TableReader r, InjectParams& p) {
  p.effects = read_effects(r, p.effects, {"contacts", "pfv"});
  p.shear_stress_ratio = r.number("shear_stress_ratio", p.shear_stress_ratio, {0, 10});
  p.pressure_step = r.number("pressure_step", p.pressure_step, Range::positive());
  p.steps_per_pressure_step = r.integer("steps_per_pressure_step", p.steps_per_pressure_step, 1);
  p.max_pressure = r.number("max_pressure", p.max_pressure, Range::positive());
  p.damping = r.number("damping", p.damping, {0, 1, false, true});
  p.rupture_slip_velocity =
      r.number("rupture_slip_velocity", p.rupture_slip_velocity, Range::positive());
  p.slip_after_rupture =
      r.number("slip_after_rupture", p.slip_after_rupture, Range::non_negative());
  p.snapshot_pressures =
      r.numbers("snapshot_pressures", p.snapshot_pressures, Range::non_negative());
  p.checkpoint_every = r.integer("checkpoint_every", p.checkpoint_every, 0);
  p.max_steps = r.integer("max_steps", p.max_steps, 0);
  p.fluid_model = r.string("fluid_model", p.fluid_model);
  if (p.fluid_model != "pfv" && p.fluid_model != "drained")
    r.fail("fluid_model", "must be \"pfv\" or \"drained\", not \"" + p.fluid_model + "\"");
  p.relax_max_steps = r.integer("relax_max_steps", p.relax_max_steps, 0);
  p.relax_damping = r.number("relax_damping", p.relax_damping, {0, 1, false, true});
  p.relax_tolerance = r.number("relax_tolerance", p.relax_tolerance, {0, 1, true, true});
  p.relax_plate_velocity =
      r.number("relax_plate_velocity", p.relax_plate_velocity, Range::positive());
  p.relax_check_interval = r.integer("relax_check_interval", p.relax_check_interval, 1);
  p.relax_max_velocity = r.number("relax_max_velocity", p.relax_max_velocity, Range::positive());
  r.finish();
}

void read_post(TableReader r, PostParams& p) {
  p.slice_thickness_diameters =
      r.number("slice_thickness_diameters", p.slice_thickness_diameters, Range::positive());
  p.slice_center_z = r.number("slice_center_z", p.slice_center_z);
  p.plate_exclusion = r.number("plate_exclusion", p.plate_exclusion);
  p.porosity_band_exclusion = r.number("porosity_band_exclusion", p.porosity_band_exclusion);
  r.finish();
}

/// "section.key=value": the value is read as a TOML value; a bare word is a string.
void apply_override(toml::table& root, const std::string& file, const std::string& text) {
  const auto eq = text.find('=');
  const auto dot = text.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq || dot == 0 || dot + 1 == eq)
    throw UserError("--set " + text + ": expected section.key=value");
  const std::string sec = text.substr(0, dot);
  const std::string key = text.substr(dot + 1, eq - dot - 1);
  const std::string value = text.substr(eq + 1);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    parsed = toml::table{{"v", value}};
  }
  if (!root.contains(sec)) root.insert(sec, toml::table{});
  auto* t = root.get_as<toml::table>(sec);
  if (!t) throw UserError(file + ": --set " + text + ": '" + sec + "' is not a table");
  t->insert_or_assign(key, *parsed.get("v"));
}

} // namespace

SceneConfig parse_scene_config(const std::string& text, const std::string& file,
                               const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    const auto& src = e.source();
    throw UserError(file + ":" + std::to_string(src.begin.line) + ": " +
                    std::string(e.description()));
  }
  for (const auto& o : overrides)
    apply_override(root, file, o);

  SceneConfig c;
  c.file = file;
  c.text = text;
  c.overrides = overrides;
  std::string all = text;
  for (const auto& o : overrides)
    all += "\n# --set " + o;
  c.sha256 = sha256_hex(all);

  for (const auto& [k, v] : root) {
    bool ok = false;
    for (const char* n : kSectionNames)
      ok = ok || k.str() == n;
    if (!ok) throw UserError(file + ": [" + std::string(k.str()) + "]: unknown section");
    if (!v.is_table())
      throw UserError(file + ": " + std::string(k.str()) + ": must be a table ([" +
                      std::string(k.str()) + "])");
  }
  auto reader = [&](const char* name) { return TableReader(section(root, name), file, name); };
  read_sample(reader("sample"), c.sample);
  read_material(reader("material"), c.material);
  read_time(reader("time"), c.time);
  read_plate_servo(reader("plate_servo"), c.plate_servo);
  read_output(reader("output"), c.output);
  read_compact(reader("compact"), c.compact);
  read_shear(reader("shear"), c.shear);
  read_fluid(reader("fluid"), c.fluid);
  read_shear_stress_servo(reader("shear_stress_servo"), c.shear_stress_servo);
  read_inject(reader("inject"), c.inject);
  read_post(reader("post"), c.post);
  return c;
}

SceneConfig load_scene_config(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UserError(path + ": cannot open config file");
  std::ostringstream s;
  s << in.rdbuf();
  return parse_scene_config(s.str(), path, overrides);
}

} // namespace gouge
