// The runs of the accuracy-against-cost study: each is one stage program started with
// --set overrides in its own folder, timed by wall clock, and reduced to the
// observables users report (steady-state friction and porosity, critical pressure,
// pore pressure history).
#pragma once

#include <map>
#include <string>
#include <vector>

namespace gouge::study {

struct StudySetup {
  std::string bin_dir;  ///< where the gouge-* programs are
  std::string config;   ///< the study scene's TOML
  std::string work_dir; ///< one sub-folder per run
  int threads = 1;
  bool quiet = false;
};

/// One run's cost and its observables (name → value; NaN when not produced).
struct RunResult {
  std::string knob;  ///< "step_factor", "remesh_interval", ...
  std::string value; ///< the knob's value as passed
  bool reference = false;
  double wall_seconds = 0;
  std::int64_t steps = 0;
  std::map<std::string, double> observables = {};
};

/// Runs `gouge-<program> --config C --in IN --out <dir>/<program>.h5 --set ...` in
/// work_dir/<name>/, returns the wall time; throws UserError naming the log on failure.
double run_program(const StudySetup& s, const std::string& name, const std::string& program,
                   const std::string& in, const std::vector<std::string>& sets);

/// Shear from `compact` to `strain` (no steady-state stop): mean friction and gap porosity
/// over the second half of the strain.
RunResult shear_to_strain(const StudySetup& s, const std::string& knob, const std::string& value,
                          const std::string& compact, double strain,
                          const std::vector<std::string>& sets);

/// Injection from `shear` to the rupture, in work_dir/<knob>-<value><folder_suffix>/: the
/// critical pressure (the trigger's level) and the interpolated onset pore pressure, and
/// its time series (kept for the comparison with the reference run): step, mean, largest,
/// imposed and smallest pore pressure, kinetic energy.
RunResult inject_to_rupture(const StudySetup& s, const std::string& knob, const std::string& value,
                            const std::string& shear, const std::vector<std::string>& sets,
                            std::vector<std::vector<double>>* pressure_history,
                            const std::string& folder_suffix = "");

/// generate + compact + shear to steady state with `count` spheres in a cell scaled as
/// count^(1/3) (the layer keeps its shape): mu_ss, porosity_ss and mu_ss_std.
RunResult sample_size_run(const StudySetup& s, std::int64_t count, double cell_x, double cell_z,
                          std::int64_t base_count);

} // namespace gouge::study
