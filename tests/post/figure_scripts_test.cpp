// The matplotlib figure scripts (scripts/figures, docs/figures.md) on a tiny pipeline's
// outputs, run as a user runs them with Debian's python3: every figure is a valid PNG of
// a sensible size, and bad input (a missing file, a checkpoint of the wrong stage, a CSV
// without the columns) is one line on stderr naming the file, exit 1, nothing written.
#include "post_fixture.hpp"
#include "stage_chain.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

using namespace gouge;
using namespace gouge::post_test;
using gouge::testing::stage_chain;
using gouge::testing::StageChain;
namespace fs = std::filesystem;

namespace {

/// Runs `/usr/bin/python3 scripts/figures/<script> <args>`; stdout and stderr kept apart.
struct ScriptRun {
  int exit_code = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

ScriptRun run_script(const std::string& script, const std::string& args, const fs::path& dir) {
  const auto out = dir / (script + ".out"), err = dir / (script + ".err");
  const std::string cmd = "/usr/bin/python3 " + source_path("scripts/figures/" + script) + " " +
                          args + " > " + out.string() + " 2> " + err.string();
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

/// Width and height from a PNG's signature and IHDR chunk; {0, 0} when it is not a PNG.
std::array<std::uint32_t, 2> png_size(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  unsigned char b[24] = {};
  in.read(reinterpret_cast<char*>(b), sizeof b);
  const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!in || !std::equal(signature, signature + 8, b) || std::string(b + 12, b + 16) != "IHDR")
    return {0, 0};
  auto be32 = [&](int at) {
    return std::uint32_t(b[at]) << 24 | std::uint32_t(b[at + 1]) << 16 |
           std::uint32_t(b[at + 2]) << 8 | std::uint32_t(b[at + 3]);
  };
  return {be32(16), be32(20)};
}

int lines(const std::string& s) {
  return int(std::count(s.begin(), s.end(), '\n'));
}

/// A short fast shear, then an injection of a few 100 kPa levels with a creep snapshot at
/// 200 kPa: inject-start.h5, inject-creep-200kPa.h5, inject.h5 (the last state stands for
/// the rupture snapshot: the scripts only require stage-inject checkpoints).
struct Tiny {
  StageChain chain;
  std::string start, creep, last, inject_csv, shear_csv;
};

Tiny tiny_pipeline(const std::string& name) {
  Tiny t;
  t.chain = stage_chain("shear", name);
  const fs::path dir = t.chain.dir;
  const RunResult r =
      run_program("inject",
                  "--config " + t.chain.config + " --quiet --in " + t.chain.shear + " --out " +
                      (dir / "inject.h5").string() +
                      " --set inject.max_steps=900 --set inject.steps_per_pressure_step=200"
                      " --set inject.pressure_step=1e5 --set output.csv_interval=100"
                      " --set 'inject.snapshot_pressures=[2e5]'",
                  dir);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  t.start = (dir / "inject-start.h5").string();
  t.creep = (dir / "inject-creep-200kPa.h5").string();
  t.last = (dir / "inject.h5").string();
  t.inject_csv = (dir / "inject.csv").string();
  t.shear_csv = (dir / "shear.csv").string();
  return t;
}

} // namespace

// One tiny pipeline (a few seconds) for both halves. Each script writes its PNGs, each a real PNG
// (signature and IHDR) at least 600 x 400 pixels (a legible three-panel or four-row figure at 150
// dpi; the smallest is the 8 x 8 inch shear series, 1200 x 1200) and below 8000 pixels a side, and
// more than 20 kB (an empty canvas of that size compresses to a few kB).
TEST(FigureScripts, ValidPngsFromATinyPipelineAndOneLineErrors) {
  const Tiny t = tiny_pipeline("figure-scripts");
  const fs::path out = t.chain.dir / "figures";
  ScriptRun r = run_script(
      "slices.py", t.start + " " + t.creep + " " + t.last + " --out " + out.string(), t.chain.dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_script("injection_series.py",
                 t.inject_csv + " --out " + (out / "injection-series.png").string() +
                     " --snapshots " + t.start + " " + t.creep,
                 t.chain.dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_script("injection_start.py",
                 t.inject_csv + " --out " + (out / "injection-start.png").string(), t.chain.dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_script("shear_series.py", t.shear_csv + " --out " + (out / "shear-series.png").string(),
                 t.chain.dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // gouge-study's CSV (its columns, two runs of one knob) gives one figure per knob.
  std::ofstream(out / "study.csv")
      << "knob,value,reference,wall_seconds,steps,observable,value_shown\n"
         "step_factor,0.1,1,20.5,1000,friction_error,0\n"
         "step_factor,0.5,0,4.1,200,friction_error,0.02\n";
  r = run_script("study.py", (out / "study.csv").string(), t.chain.dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* name :
       {"step_factor.png", "slice-rotation.png", "slice-forces.png", "slice-sliding.png",
        "injection-series.png", "injection-start.png", "shear-series.png"}) {
    const auto [w, h] = png_size(out / name);
    EXPECT_GE(w, 600u) << name;
    EXPECT_GE(h, 400u) << name;
    EXPECT_LT(w, 8000u) << name;
    EXPECT_LT(h, 8000u) << name;
    EXPECT_GT(fs::file_size(out / name), 20000u) << name;
  }
  for (const char* script : {"slices.py", "injection_series.py", "injection_start.py",
                             "shear_series.py", "study.py", "critical_pressure.py"}) {
    r = run_script(script, "--help", t.chain.dir);
    EXPECT_EQ(r.exit_code, 0) << script << r.err;
    EXPECT_NE(r.out.find("usage:"), std::string::npos) << script << r.out;
  }

  // Bad input: exit 1, exactly one line on stderr naming the file (and the attribute or
  // column), and nothing more written.
  const fs::path bad_out = t.chain.dir / "figures-bad";
  const std::string missing = (t.chain.dir / "missing.h5").string();
  struct Case {
    std::string script, args, names, what;
  };
  const std::vector<Case> cases = {
      {"slices.py", t.start + " " + missing + " " + t.last + " --out " + bad_out.string(), missing,
       "no such file"},
      // The shear checkpoint is not an injection stage.
      {"slices.py", t.chain.shear + " " + t.creep + " " + t.last + " --out " + bad_out.string(),
       t.chain.shear, "'stage' is 'shear'"},
      {"slices.py", "--stem " + (t.chain.dir / "nothing").string() + " --out " + bad_out.string(),
       "nothing-start.h5", "no such file"},
      {"injection_series.py", t.shear_csv + " --out " + (bad_out / "i.png").string(), t.shear_csv,
       "no column 'imposed_pressure'"},
      {"injection_series.py",
       t.inject_csv + " --out " + (bad_out / "i.png").string() + " --snapshots " + t.chain.compact,
       t.chain.compact, "'stage' is 'compact'"},
      {"shear_series.py", missing + " --out " + (bad_out / "s.png").string(), missing,
       "no such file"},
      // injection_start.py needs the checkpoint beside the CSV for tau_target.
      {"injection_start.py", t.shear_csv + " --out " + (bad_out / "s.png").string(), t.shear_csv,
       "no column 'imposed_pressure'"},
      // A folder that is not a sweep's output.
      {"critical_pressure.py", t.chain.dir.string() + " --out " + (bad_out / "p.png").string(),
       t.chain.dir.string(), "no inject-* instance folders"},
  };
  for (const Case& c : cases) {
    const ScriptRun bad = run_script(c.script, c.args, t.chain.dir);
    EXPECT_EQ(bad.exit_code, 1) << c.script << " " << c.args << "\n" << bad.err;
    EXPECT_EQ(lines(bad.err), 1) << bad.err;
    EXPECT_NE(bad.err.find(c.names), std::string::npos) << bad.err;
    EXPECT_NE(bad.err.find(c.what), std::string::npos) << bad.err;
    EXPECT_FALSE(fs::exists(bad_out)) << c.script << " wrote into " << bad_out;
  }
}
