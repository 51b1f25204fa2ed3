// gouge-study: what accuracy costs in time. Sweeps each knob that trades one for the
// other on a study scene (time-step factor, pore-mesh remesh interval and deformation
// tolerance, fluid sub-cycling, sample size), runs the stage programs with --set
// overrides, and measures each run's error against a fine reference run of the same
// scene on the observables users report: steady-state friction and porosity, the
// critical pressure of the injection and the pore-pressure history. Writes study.csv,
// study.md and one PNG per knob into --out.
#include "config/scene_config.hpp"
#include "core/errors.hpp"
#include "io/stage_cli.hpp"
#include "study_report.hpp"
#include "study_runs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <set>

using namespace gouge;
using namespace gouge::study;

namespace {

std::string shown(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

/// |x − x_ref| for each observable `key`, stored as key + "_error".
void add_errors(std::vector<RunResult>& runs, const std::vector<std::string>& keys) {
  const auto ref = std::find_if(runs.begin(), runs.end(), [](auto& r) { return r.reference; });
  if (ref == runs.end()) return;
  const RunResult base = *ref;
  for (auto& r : runs)
    for (const auto& k : keys)
      r.observables[k + "_error"] = std::abs(r.observables[k] - base.observables.at(k));
}

/// The largest difference of the mean pore pressure from the reference run's at the same
/// step, over the steps both runs reached before the earlier of their ruptures.
double pressure_history_error(const std::vector<std::vector<double>>& a,
                              const std::vector<std::vector<double>>& ref, double pc,
                              double pc_ref) {
  const double limit = std::isfinite(pc) && std::isfinite(pc_ref) ? std::min(pc, pc_ref) : INFINITY;
  double worst = 0;
  std::size_t j = 0;
  for (std::size_t i = 0; i < a[0].size(); ++i) {
    while (j < ref[0].size() && ref[0][j] < a[0][i])
      ++j;
    if (j == ref[0].size()) break;
    if (ref[0][j] != a[0][i] || a[3][i] >= limit) continue;
    worst = std::max(worst, std::abs(a[1][i] - ref[1][j]));
  }
  return worst;
}

/// Medians over the creep rows of an injection (imposed pressure above 0 and below the
/// critical pressure): the largest departure of a pore's pressure from the imposed one,
/// max(P_max - P_imposed, P_imposed - P_min), and the kinetic energy. Means and the
/// critical pressure can agree while the pores' pressures swing and the grains rattle
/// (fluid forces held over sub-cycled steps); these two show it.
std::pair<double, double> creep_medians(const std::vector<std::vector<double>>& h, double pc) {
  std::vector<double> spread, energy;
  for (std::size_t i = 0; i < h[0].size(); ++i) {
    const double imposed = h[3][i];
    if (!(imposed > 0) || (std::isfinite(pc) && imposed >= pc)) continue;
    spread.push_back(std::max(h[2][i] - imposed, imposed - h[4][i]));
    energy.push_back(h[5][i]);
  }
  const auto median = [](std::vector<double> v) {
    if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
    const std::size_t m = v.size() / 2;
    std::nth_element(v.begin(), v.begin() + m, v.end());
    if (v.size() % 2) return v[m];
    return 0.5 * (v[m] + *std::max_element(v.begin(), v.begin() + m));
  };
  return {median(spread), median(energy)};
}

/// The run folder's suffix of replicate `rep` of `count` ("" with one replicate, so a
/// one-shear study keeps its folders' names).
std::string replicate_suffix(std::size_t rep, std::size_t count) {
  return count > 1 ? "-seed" + std::to_string(rep + 1) : "";
}

/// One row for one value from its runs on each replicate shear: every observable's mean
/// over the replicates that produced it (an onset or a rupture not reached is left out),
/// the mean wall time and steps of one run, and for each of `scattered` its standard
/// deviation over the replicates as <key>_seed_sd (with two or more).
RunResult mean_over_replicates(const std::vector<RunResult>& runs,
                               const std::vector<std::string>& scattered) {
  RunResult m;
  m.knob = runs.front().knob;
  m.value = runs.front().value;
  m.reference = runs.front().reference;
  std::map<std::string, std::vector<double>> values;
  for (const auto& r : runs) {
    m.wall_seconds += r.wall_seconds / double(runs.size());
    m.steps += r.steps;
    for (const auto& [key, v] : r.observables)
      if (std::isfinite(v))
        values[key].push_back(v);
      else
        values[key];
  }
  m.steps /= std::int64_t(runs.size());
  for (const auto& [key, v] : values) {
    double sum = 0;
    for (double x : v)
      sum += x;
    const double mean = v.empty() ? NAN : sum / double(v.size());
    m.observables[key] = mean;
    if (std::find(scattered.begin(), scattered.end(), key) == scattered.end() || runs.size() < 2)
      continue;
    double ss = 0;
    for (double x : v)
      ss += (x - mean) * (x - mean);
    m.observables[key + "_seed_sd"] = v.size() > 1 ? std::sqrt(ss / double(v.size() - 1)) : NAN;
  }
  return m;
}

/// With replicate shears, a sentence comparing the knob's largest onset error with the
/// scatter of the reference's onset between the seeds.
std::string replicates_sentence(const KnobReport& k, std::size_t count) {
  if (count < 2) return "";
  double sd = NAN, worst = NAN;
  for (const auto& r : k.runs) {
    const auto sd_it = r.observables.find("onset_pore_pressure_seed_sd");
    const auto error_it = r.observables.find("onset_pore_pressure_error");
    if (r.reference && sd_it != r.observables.end()) sd = sd_it->second;
    if (!r.reference && error_it != r.observables.end() && std::isfinite(error_it->second))
      worst = std::isnan(worst) ? error_it->second : std::max(worst, error_it->second);
  }
  const auto kpa = [](double pa) {
    return std::isfinite(pa) ? shown(std::round(pa / 100) / 10) : std::string("—");
  };
  return " Over " + std::to_string(count) + " replicate shears the reference's onset pore " +
         "pressure has a standard deviation of " + kpa(sd) +
         " kPa between seeds; the largest mean onset error of the other values is " + kpa(worst) +
         " kPa.";
}

/// One sentence from the runs: the cost and the error of the default against the reference.
std::string summary(const KnobReport& k, const std::string& default_value,
                    const std::string& what) {
  const RunResult* ref = nullptr;
  const RunResult* def = nullptr;
  for (const auto& r : k.runs) {
    if (r.reference) ref = &r;
    if (r.value == default_value) def = &r;
  }
  if (!ref || !def || k.errors.empty()) return what;
  std::string s = what + " Measured: the default " + def->value + " takes " +
                  shown(std::round(10 * def->wall_seconds) / 10) + " s against " +
                  shown(std::round(10 * ref->wall_seconds) / 10) + " s for the reference " +
                  ref->value + ", at an error of ";
  for (std::size_t e = 0; e < k.errors.size(); ++e) {
    const auto it = def->observables.find(k.errors[e].key);
    s += (e ? " and " : "") +
         shown(it == def->observables.end() ? NAN : k.errors[e].factor * it->second) + " (" +
         k.errors[e].title + ")";
  }
  return s + ".";
}

} // namespace

int main(int argc, char** argv) {
  std::string compact, work = "runs/study";
  std::vector<std::string> shears;
  std::vector<std::string> knobs = {"step_factor",    "remesh_interval", "remesh_strain_tolerance",
                                    "solve_interval", "solve_precision", "sample_size"};
  std::vector<std::int64_t> sizes;
  std::vector<double> step_factors = {0.1, 0.2, 0.3, 0.5, 0.7, 0.9};
  double strain = 0.3;
  std::int64_t steps_per_level = 1000;
  StageSpec spec{
      .program = "gouge-study",
      .description = "Accuracy against cost: sweeps of the time step, remesh policy, fluid "
                     "sub-cycling, pressure-solve precision and sample size, errors against a "
                     "fine reference run",
      .needs_in = false,
      .extra_flags = [&](CLI::App& app) {
        app.add_option("--compact", compact,
                       "compacted checkpoint of the study scene (time-step sweep)");
        app.add_option("--shear", shears,
                       "steady-state shear checkpoint(s) of the remesh, sub-cycling and "
                       "precision sweeps; several (the scene sheared from other seeds) run every "
                       "value on each, to set each error against the scatter between seeds");
        app.add_option("--work", work, "folder for the runs (default runs/study)");
        app.add_option("--knobs", knobs,
                       "knobs to sweep (default all: step_factor remesh_interval "
                       "remesh_strain_tolerance solve_interval sample_size)");
        app.add_option("--sizes", sizes,
                       "sphere counts of the sample-size sweep (default count/4, "
                       "count/2, count)");
        app.add_option("--step-factors", step_factors,
                       "[time] step_factor values of the time-step sweep; the smallest is the "
                       "reference (default 0.1 0.2 0.3 0.5 0.7 0.9)")
            ->check(CLI::PositiveNumber);
        app.add_option("--strain", strain,
                       "shear strain of each time-step run (default 0.3); "
                       "friction and porosity are means over its second half")
            ->check(CLI::PositiveNumber);
        app.add_option("--steps-per-level", steps_per_level,
                       "[inject] steps_per_pressure_step of the injection runs "
                       "(default 1000)")
            ->check(CLI::PositiveNumber);
      }};
  return run_stage(argc, argv, spec, [&](const StageOptions& o) {
    const SceneConfig cfg = load_scene_config(o.config, o.set);
    const std::set<std::string> known = {
        "step_factor",    "remesh_interval", "remesh_strain_tolerance",
        "solve_interval", "solve_precision", "sample_size"};
    for (const auto& k : knobs)
      if (!known.contains(k)) throw UserError("--knobs: unknown knob '" + k + "'");
    auto wants = [&](const char* k) {
      return std::find(knobs.begin(), knobs.end(), k) != knobs.end();
    };
    const bool needs_compact = wants("step_factor");
    const bool needs_shear = wants("remesh_interval") || wants("remesh_strain_tolerance") ||
                             wants("solve_interval") || wants("solve_precision");
    if (needs_compact) require_input_file("--compact", compact);
    // Each step factor checked against [time] step_factor's range before any run; the
    // smallest is the reference.
    std::sort(step_factors.begin(), step_factors.end());
    step_factors.erase(std::unique(step_factors.begin(), step_factors.end()), step_factors.end());
    if (wants("step_factor"))
      for (double f : step_factors) {
        auto sets = o.set;
        sets.push_back("time.step_factor=" + shown(f));
        (void)load_scene_config(o.config, sets);
      }
    if (needs_shear && shears.empty()) require_input_file("--shear", "");
    for (const auto& shear : shears)
      require_input_file("--shear", shear);
    std::filesystem::create_directories(o.out);
    StudySetup s{std::filesystem::path(argv[0]).parent_path().string(), o.config, work,
                 o.threads > 0 ? o.threads : 1, o.quiet};
    if (s.bin_dir.empty()) s.bin_dir = ".";
    std::vector<std::string> base_sets = o.set;
    std::vector<KnobReport> reports;

    if (wants("step_factor")) {
      KnobReport k{"step_factor", "", {}, {}, {}};
      for (double f : step_factors) {
        auto sets = base_sets;
        sets.push_back("time.step_factor=" + shown(f));
        RunResult r = shear_to_strain(s, k.knob, shown(f), compact, strain, sets);
        r.reference = f == step_factors.front();
        k.runs.push_back(r);
      }
      add_errors(k.runs, {"friction", "porosity"});
      k.columns = {{"friction", "friction", 1},
                   {"friction_error", "friction error", 1},
                   {"porosity", "porosity", 1},
                   {"porosity_error", "porosity error", 1}};
      k.errors = {{"friction_error", "friction error", 1}, {"porosity_error", "porosity error", 1}};
      k.summary = summary(k, shown(cfg.time.step_factor),
                          "dt = f · r_min sqrt(ρ/E): the cost goes as 1/f; a shear to strain " +
                              shown(strain) +
                              " from the compacted state, friction and porosity "
                              "averaged over its second half.");
      reports.push_back(k);
    }

    // The injection sweeps share one reference per knob and replicate shear; the pressure
    // rises by [inject] pressure_step every steps_per_level steps up to the rupture. Each
    // value runs on every replicate shear (the same scene sheared from other seeds): its
    // errors are against that replicate's reference, and the table shows their means over
    // the replicates beside the scatter of the reference itself between them, the chaotic
    // variation an error has to stand out from.
    auto inject_sweep = [&](const std::string& knob, const std::string& key,
                            const std::vector<std::string>& values, const std::string& reference,
                            const std::vector<std::string>& fixed, const std::string& what,
                            const std::string& default_value) {
      KnobReport k{knob, "", {}, {}, {}};
      const auto ref =
          std::size_t(std::find(values.begin(), values.end(), reference) - values.begin());
      std::vector<std::vector<RunResult>> by_value(values.size());
      for (std::size_t rep = 0; rep < shears.size(); ++rep) {
        std::vector<RunResult> runs;
        std::vector<std::vector<std::vector<double>>> histories;
        for (const auto& v : values) {
          auto sets = base_sets;
          sets.insert(sets.end(), fixed.begin(), fixed.end());
          sets.push_back("inject.steps_per_pressure_step=" + std::to_string(steps_per_level));
          sets.push_back(key + "=" + v);
          histories.emplace_back();
          RunResult r = inject_to_rupture(s, knob, v, shears[rep], sets, &histories.back(),
                                          replicate_suffix(rep, shears.size()));
          r.reference = v == reference;
          runs.push_back(r);
        }
        add_errors(runs, {"critical_pressure", "onset_pore_pressure"});
        for (std::size_t i = 0; i < runs.size(); ++i) {
          runs[i].observables["pressure_history_error"] = pressure_history_error(
              histories[i], histories[ref], runs[i].observables["critical_pressure"],
              runs[ref].observables["critical_pressure"]);
          const auto [spread, energy] =
              creep_medians(histories[i], runs[i].observables["critical_pressure"]);
          runs[i].observables["creep_pressure_spread"] = spread;
          runs[i].observables["creep_kinetic_energy"] = energy;
          by_value[i].push_back(runs[i]);
        }
      }
      for (const auto& replicates : by_value)
        k.runs.push_back(
            mean_over_replicates(replicates, {"onset_pore_pressure", "critical_pressure"}));
      k.columns = {{"onset_pore_pressure", "onset pore pressure [kPa]", 1e-3},
                   {"onset_pore_pressure_error", "onset error [kPa]", 1e-3},
                   {"critical_pressure", "trigger pressure [kPa]", 1e-3},
                   {"critical_pressure_error", "trigger pressure error [kPa]", 1e-3},
                   {"pressure_history_error", "mean pore pressure error [kPa]", 1e-3},
                   {"creep_pressure_spread", "creep pore pressure spread [kPa]", 1e-3},
                   {"creep_kinetic_energy", "creep kinetic energy [µJ]", 1e6},
                   {"fluid_solve_seconds", "fluid solve time [s]", 1}};
      if (shears.size() > 1) {
        k.columns.insert(k.columns.begin() + 1,
                         {"onset_pore_pressure_seed_sd", "onset sd over seeds [kPa]", 1e-3});
        k.columns.insert(k.columns.begin() + 4,
                         {"critical_pressure_seed_sd", "trigger sd over seeds [kPa]", 1e-3});
      }
      k.errors = {{"onset_pore_pressure_error", "onset error [kPa]", 1e-3},
                  {"pressure_history_error", "mean pore pressure error [kPa]", 1e-3}};
      k.summary = summary(k, default_value, what) + replicates_sentence(k, shears.size());
      reports.push_back(k);
    };
    if (wants("remesh_interval"))
      inject_sweep("remesh_interval", "fluid.remesh_interval", {"250", "1000", "4000"}, "250",
                   {"fluid.remesh_lag=0"},
                   "Steps between pore-mesh rebuilds (each rebuild: triangulation, geometry and "
                   "a new Cholesky factorization); the deformation tolerance also applies. Each "
                   "run builds and switches at the trigger (remesh_lag 0), so that a new mesh "
                   "comes at the step its value says.",
                   std::to_string(cfg.fluid.remesh_interval));
    if (wants("remesh_strain_tolerance"))
      inject_sweep("remesh_strain_tolerance", "fluid.remesh_strain_tolerance",
                   {"0.01", "0.05", "0.2"}, "0.01", {"fluid.remesh_lag=0"},
                   "Relative change of a pore cell's volume that forces an early remesh. Each run "
                   "builds and switches at the trigger (remesh_lag 0): a lagged remesh would "
                   "come remesh_lag steps after the change that called for it.",
                   shown(cfg.fluid.remesh_strain_tolerance));
    if (wants("solve_interval"))
      inject_sweep("solve_interval", "fluid.solve_interval", {"1", "2", "5", "10"}, "1", {},
                   "DEM steps per fluid step (sub-cycling: the pressure is solved every N steps "
                   "with the mean volume rate, and the fluid forces held in between).",
                   std::to_string(cfg.fluid.solve_interval));
    if (wants("solve_precision"))
      inject_sweep("solve_precision", "fluid.solve_precision", {"double", "mixed"}, "double", {},
                   "The pressure solve: one double-precision substitution per fluid step, or "
                   "refinement of the previous pressures by a single-precision copy of the "
                   "factor to a componentwise backward error of [fluid] solve_tolerance.",
                   cfg.fluid.mixed_precision_solve ? "mixed" : "double");

    if (wants("sample_size")) {
      KnobReport k{"sample_size", "", {}, {}, {}};
      if (sizes.empty()) sizes = {cfg.sample.count / 4, cfg.sample.count / 2, cfg.sample.count};
      const std::int64_t largest = *std::max_element(sizes.begin(), sizes.end());
      for (std::int64_t n : sizes) {
        RunResult r = sample_size_run(s, n, cfg.sample.cell_x, cfg.sample.cell_z, cfg.sample.count);
        r.reference = n == largest;
        k.runs.push_back(r);
      }
      add_errors(k.runs, {"friction", "porosity"});
      k.columns = {{"friction", "mu_ss", 1},
                   {"friction_std", "mu scatter (std)", 1},
                   {"friction_error", "mu_ss error", 1},
                   {"porosity", "porosity_ss", 1},
                   {"porosity_error", "porosity error", 1},
                   {"steady", "steady (1) or max_strain (0)", 1}};
      k.errors = {{"friction_error", "mu_ss error", 1}, {"porosity_error", "porosity error", 1}};
      k.summary = "Spheres in the layer (the cell scaled as count^(1/3), so the layer keeps its "
                  "shape), each generated, compacted and sheared to steady state; the largest "
                  "is the reference. The cost grows faster than the count (more steps to the "
                  "same strain in a thicker layer); the scatter of μ shrinks with it.";
      reports.push_back(k);
    }
    // The scene named as its folder and file (configs/demo.toml), not as a machine's path.
    const std::filesystem::path cp(o.config);
    const std::string scene = (cp.parent_path().filename() / cp.filename()).string();
    write_study(o.out, scene + (o.set.empty() ? "" : " with overrides"), reports);
    std::printf("gouge-study: wrote %s/study.md and study.csv (%zu knobs; their figures: "
                "scripts/figures/study.py)\n",
                o.out.c_str(), reports.size());
  });
}
