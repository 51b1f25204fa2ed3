#include "study_runs.hpp"

#include "core/errors.hpp"
#include "io/checkpoint.hpp"
#include "io/series_csv.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <sys/wait.h>

namespace gouge::study {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string quoted(const std::string& s) {
  return "'" + s + "'";
}

std::string run_folder(const StudySetup& s, const std::string& name) {
  const auto dir = std::filesystem::path(s.work_dir) / name;
  std::filesystem::create_directories(dir);
  return dir.string();
}

SeriesTable read_table(const std::string& csv) {
  auto t = read_series_csv(csv);
  if (!t) throw UserError(csv + ": not a stage time series");
  return *t;
}

const std::vector<double>& column(const SeriesTable& t, const std::string& name) {
  const int c = t.find(name);
  if (c < 0) throw UserError(t.path + ": no column '" + name + "'");
  return t.columns[std::size_t(c)];
}

double result(const CheckpointInfo& info, const std::string& key) {
  auto it = info.results.find(key);
  return it == info.results.end() ? kNaN : it->second;
}

} // namespace

double run_program(const StudySetup& s, const std::string& name, const std::string& program,
                   const std::string& in, const std::vector<std::string>& sets) {
  const std::string dir = run_folder(s, name);
  const std::string out = dir + "/" + program + ".h5", log = dir + "/" + program + ".log";
  std::ostringstream cmd;
  cmd << quoted(s.bin_dir + "/gouge-" + program) << " --quiet --config " << quoted(s.config)
      << " --threads " << s.threads << " --out " << quoted(out);
  if (!in.empty()) cmd << " --in " << quoted(in);
  for (const auto& set : sets)
    cmd << " --set " << quoted(set);
  cmd << " > " << quoted(log) << " 2>&1";
  if (!s.quiet) std::fprintf(stderr, "[study] %s: gouge-%s ...\n", name.c_str(), program.c_str());
  const auto t0 = std::chrono::steady_clock::now();
  const int status = std::system(cmd.str().c_str());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw UserError("gouge-" + program + " failed in the study run '" + name + "' (see " + log +
                    ")");
  if (!s.quiet) std::fprintf(stderr, "[study] %s: %.1f s\n", name.c_str(), wall);
  return wall;
}

RunResult shear_to_strain(const StudySetup& s, const std::string& knob, const std::string& value,
                          const std::string& compact, double strain,
                          const std::vector<std::string>& sets) {
  RunResult r{knob, value};
  std::vector<std::string> all = sets;
  // Run to `strain` exactly: no steady-state stop before it.
  all.push_back("shear.max_strain=" + std::to_string(strain));
  all.push_back("shear.min_strain=" + std::to_string(10 * strain));
  const std::string name = knob + "-" + value;
  r.wall_seconds = run_program(s, name, "shear", compact, all);
  const SeriesTable t = read_table(s.work_dir + "/" + name + "/shear.csv");
  const auto& e = column(t, "shear_strain");
  const auto& mu = column(t, "friction");
  const auto& n = column(t, "porosity_gap");
  double sum_mu = 0, sum_n = 0;
  int count = 0;
  for (std::size_t k = 0; k < t.rows(); ++k)
    if (e[k] >= 0.5 * strain) {
      sum_mu += mu[k];
      sum_n += n[k];
      ++count;
    }
  r.observables["friction"] = count ? sum_mu / count : kNaN;
  r.observables["porosity"] = count ? sum_n / count : kNaN;
  const auto& step = column(t, "step");
  r.steps = t.rows() > 1 ? std::int64_t(step.back() - step.front()) : 0;
  return r;
}

RunResult inject_to_rupture(const StudySetup& s, const std::string& knob, const std::string& value,
                            const std::string& shear, const std::vector<std::string>& sets,
                            std::vector<std::vector<double>>* history,
                            const std::string& folder_suffix) {
  RunResult r{knob, value};
  const std::string name = knob + "-" + value + folder_suffix;
  r.wall_seconds = run_program(s, name, "inject", shear, sets);
  CheckpointInfo info;
  read_checkpoint(s.work_dir + "/" + name + "/inject.h5", &info, {"inject"});
  r.observables["critical_pressure"] = result(info, "critical_pressure");
  r.observables["onset_pore_pressure"] = result(info, "onset_pore_pressure");
  const SeriesTable t = read_table(s.work_dir + "/" + name + "/inject.csv");
  const auto& step = column(t, "step");
  r.steps = t.rows() > 1 ? std::int64_t(step.back() - step.front()) : 0;
  // The column is the solve time accumulated since the stage started.
  const auto& solve = column(t, "fluid_solve_time");
  r.observables["fluid_solve_seconds"] = solve.empty() ? kNaN : solve.back();
  if (history)
    *history = {step,
                column(t, "mean_pore_pressure"),
                column(t, "max_pore_pressure"),
                column(t, "imposed_pressure"),
                column(t, "min_pore_pressure"),
                column(t, "kinetic_energy")};
  return r;
}

RunResult sample_size_run(const StudySetup& s, std::int64_t count, double cell_x, double cell_z,
                          std::int64_t base_count) {
  RunResult r{"sample_size", std::to_string(count)};
  const double scale = std::cbrt(double(count) / double(base_count));
  const std::vector<std::string> sample = {"sample.count=" + std::to_string(count),
                                           "sample.cell_x=" + std::to_string(cell_x * scale),
                                           "sample.cell_z=" + std::to_string(cell_z * scale)};
  const std::string name = "sample_size-" + std::to_string(count);
  const std::string dir = s.work_dir + "/" + name;
  r.wall_seconds += run_program(s, name, "generate", "", sample);
  r.wall_seconds += run_program(s, name, "compact", dir + "/generate.h5", sample);
  r.wall_seconds += run_program(s, name, "shear", dir + "/compact.h5", sample);
  CheckpointInfo info;
  read_checkpoint(dir + "/shear.h5", &info, {"shear"});
  r.observables["friction"] = result(info, "mu_ss");
  r.observables["porosity"] = result(info, "porosity_ss");
  r.observables["friction_std"] = result(info, "mu_ss_std");
  r.observables["steady"] = result(info, "steady");
  const SeriesTable t = read_table(dir + "/shear.csv");
  const auto& step = column(t, "step");
  r.steps = t.rows() > 1 ? std::int64_t(step.back() - step.front()) : 0;
  return r;
}

} // namespace gouge::study
