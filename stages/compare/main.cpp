// gouge-compare: compares two HDF5 checkpoints dataset by dataset and attribute
// by attribute (every object in the files), prints the largest absolute and
// relative difference of each dataset, and exits 0 when all agree within
// |a − b| <= atol + rtol·|b|, 1 when they do not, 2 when they could not be
// compared (a missing or unreadable file, a bad flag, config or --set).
// Defaults rtol = atol = 0: bit-exact; wall-clock figures (kDefaultCompareIgnore)
// are left out unless --strict.
#include "config/scene_config.hpp"
#include "core/errors.hpp"
#include "io/compare_hdf5.hpp"
#include "io/stage_cli.hpp"

#include <cstdio>

using namespace gouge;

int main(int argc, char** argv) {
  std::vector<std::string> files;
  CompareTolerance tol;
  std::vector<std::string> ignore;
  bool strict = false;
  StageSpec spec{
      .program = "gouge-compare",
      .description = "Compare two checkpoints dataset by dataset (exit 0 agree, 1 differ, 2 could "
                     "not compare)",
      .needs_config = false,
      .needs_in = false,
      .needs_out = false,
      .extra_flags =
          [&](CLI::App& app) {
            app.add_option("files", files, "the two HDF5 files A and B")->required()->expected(2);
            app.add_option("--rtol", tol.rtol, "relative tolerance (to |B|), default 0")
                ->check(CLI::NonNegativeNumber);
            app.add_option("--atol", tol.atol, "absolute tolerance, default 0")
                ->check(CLI::NonNegativeNumber);
            app.add_option("--ignore", ignore,
                           "object or attribute to skip: full name (/particles/velocity, "
                           "/@code_version), a group (/time_series) or a name (code_version); "
                           "repeatable");
            app.add_flag("--strict", strict,
                         "compare the wall-clock figures too (/time_series/wall_clock)");
          },
      .user_error_exit = kExitNumericalError};
  return run_stage(argc, argv, spec, [&](const StageOptions& o) {
    for (const auto& f : files)
      require_input_file("file", f);
    // gouge-compare reads no config, but one given is checked (with its --set), as everywhere.
    if (!o.set.empty() && o.config.empty()) throw UserError("--set needs --config");
    if (!o.config.empty()) load_scene_config(o.config, o.set);
    if (!strict)
      ignore.insert(ignore.end(), kDefaultCompareIgnore.begin(), kDefaultCompareIgnore.end());
    const auto result = compare_hdf5_files(files[0], files[1], tol, ignore);
    std::size_t differ = 0, datasets = 0, attributes = 0;
    std::string first;
    for (const ObjectComparison& c : result) {
      (c.is_attribute ? attributes : datasets) += 1;
      if (!c.agree) {
        ++differ;
        if (first.empty()) first = c.name;
      }
      // Every dataset gets a line; an attribute only when it differs.
      if (c.is_attribute && c.agree) continue;
      if (!c.problem.empty())
        std::printf("%-44s %s  %s\n", c.name.c_str(), c.agree ? "ok     " : "DIFFERS",
                    c.problem.c_str());
      else if (c.numeric)
        std::printf("%-44s %s  n=%zu  max|a-b|=%.3g  max rel=%.3g\n", c.name.c_str(),
                    c.agree ? "ok     " : "DIFFERS", c.elements, c.max_abs, c.max_rel);
      else
        std::printf("%-44s %s  n=%zu\n", c.name.c_str(), c.agree ? "ok     " : "DIFFERS",
                    c.elements);
    }
    std::printf("%zu datasets, %zu attributes compared (rtol %g, atol %g): %zu differ\n", datasets,
                attributes, tol.rtol, tol.atol, differ);
    std::fflush(stdout);
    if (differ)
      throw ExitStatus(1, files[0] + " vs " + files[1] + ": " + std::to_string(differ) +
                              " objects differ beyond tolerance (first: " + first + ")");
  });
}
