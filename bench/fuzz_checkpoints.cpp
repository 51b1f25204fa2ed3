// bench-fuzz_checkpoints: random single-dataset edits of small checkpoints, each fed to a
// stage program as a user would (issue 28). One element of one dataset, or one numeric
// root attribute, is replaced by a value picked to break something (NaN, ±inf, 0, a sign
// flip, a factor of 1e±6, a nudge, an out-of-range integer); the stage then runs under a
// 60 s timeout and its outcome is counted:
//   refused   exit 1 with a one-line error naming the edited file
//   failed    exit 2 with a diagnostic (a numerical failure the run itself found)
//   ran       exit 0 (the edit was harmless, e.g. a velocity nudged)
//   late      exit 1 not naming the input (refused only after the run)  }
//   hang      the timeout fired                                         } none may happen
//   crash     a signal or any other exit code                           }
// Not in the suite: it runs a few hundred programs per stage (minutes).
//
// usage: bench-fuzz_checkpoints DIR [EDITS_PER_STAGE=200] [SEED=1]
//   DIR holds generate.h5, compact.h5 and shear.h5 of configs/test_small.toml (as the
//   robustness harness makes them: tests/robustness/robustness_test.py --keep) and small.toml.
#include "core/random.hpp"
#include "io/hdf5_file.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

using namespace gouge;
namespace fs = std::filesystem;

namespace {

struct Target {
  std::string name; ///< dataset path, or "@attr" for a root attribute
  bool integer = false;
  std::size_t elements = 0;
};

/// The numeric datasets and root attributes of a checkpoint.
std::vector<Target> targets_of(const std::string& path) {
  std::vector<Target> out;
  h5::Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  for (const std::string& group : h5::link_names(f.get())) {
    if (h5::object_type(f.get(), group) != H5I_GROUP) continue;
    h5::Handle g(H5Gopen2(f.get(), group.c_str(), H5P_DEFAULT), H5Gclose);
    for (const std::string& name : h5::link_names(g.get())) {
      const std::string full = "/" + group + "/" + name;
      if (h5::object_type(f.get(), full) != H5I_DATASET) continue;
      const h5::DatasetInfo info = h5::dataset_info(f.get(), full);
      if (info.type_class != H5T_FLOAT && info.type_class != H5T_INTEGER) continue;
      std::size_t n = 1;
      for (hsize_t d : info.dims)
        n *= d;
      if (n == 0 || group == "time_series") continue; // a record, not state
      out.push_back({full, info.type_class == H5T_INTEGER, n});
    }
  }
  for (const std::string& a : h5::attribute_names(f.get())) {
    bool single = false;
    const H5T_class_t c = h5::attribute_class(f.get(), a, &single);
    if (single && (c == H5T_FLOAT || c == H5T_INTEGER))
      out.push_back({"@" + a, c == H5T_INTEGER, 1});
  }
  return out;
}

double bad_real(double v, Random& rng) {
  switch (int(rng.uniform(0, 9))) {
  case 0:
    return NAN;
  case 1:
    return INFINITY;
  case 2:
    return -INFINITY;
  case 3:
    return 0;
  case 4:
    return -v;
  case 5:
    return v * 1e6;
  case 6:
    return v * 1e-6;
  case 7:
    return v * (1 + 1e-3);
  default:
    return rng.uniform(-1, 1);
  }
}

std::int64_t bad_integer(std::int64_t v, Random& rng) {
  switch (int(rng.uniform(0, 6))) {
  case 0:
    return -1;
  case 1:
    return 7;
  case 2:
    return v + 1;
  case 3:
    return -v - 5;
  case 4:
    return std::int64_t(1) << 40;
  default:
    return 0;
  }
}

/// Applies one random edit to `path` in place; returns what it did.
std::string edit(const std::string& path, Random& rng) {
  const std::vector<Target> targets = targets_of(path);
  const Target& t = targets[std::size_t(rng.uniform(0, double(targets.size()))) % targets.size()];
  const std::size_t k = std::size_t(rng.uniform(0, double(t.elements))) % t.elements;
  h5::Handle f(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
  std::ostringstream what;
  if (t.name[0] == '@') {
    const std::string a = t.name.substr(1);
    h5::Handle attr(H5Aopen(f.get(), a.c_str(), H5P_DEFAULT), H5Aclose);
    if (t.integer) {
      std::int64_t v = 0;
      H5Aread(attr.get(), H5T_NATIVE_INT64, &v);
      const std::int64_t w = bad_integer(v, rng);
      H5Awrite(attr.get(), H5T_NATIVE_INT64, &w);
      what << t.name << " " << v << " -> " << w;
    } else {
      double v = 0;
      H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &v);
      const double w = bad_real(v, rng);
      H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, &w);
      what << t.name << " " << v << " -> " << w;
    }
    return what.str();
  }
  h5::Handle ds(H5Dopen2(f.get(), t.name.c_str(), H5P_DEFAULT), H5Dclose);
  if (t.integer) {
    std::vector<std::int64_t> v(t.elements);
    H5Dread(ds.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    const std::int64_t old = v[k];
    v[k] = bad_integer(old, rng);
    H5Dwrite(ds.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    what << t.name << "[" << k << "] " << old << " -> " << v[k];
  } else {
    std::vector<double> v(t.elements);
    H5Dread(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    const double old = v[k];
    v[k] = bad_real(old, rng);
    H5Dwrite(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    what << t.name << "[" << k << "] " << old << " -> " << v[k];
  }
  return what.str();
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

} // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s DIR [EDITS_PER_STAGE=200] [SEED=1]\n", argv[0]);
    return 1;
  }
  h5::silence_errors();
  const fs::path dir = fs::absolute(argv[1]);
  const int edits = argc > 2 ? std::atoi(argv[2]) : 200;
  Random rng(argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 1);
  const std::string bin = GOUGE_BIN_DIR;
  const std::string config = (dir / "small.toml").string();
  struct Stage {
    std::string program, input, args;
  };
  // Short runs: a state that gets past the reader and the first steps is counted as ran.
  const std::vector<Stage> stages = {
      {"compact", "generate.h5", "--set compact.max_steps=300"},
      {"shear", "compact.h5", "--set shear.max_steps=300"},
      {"inject", "shear.h5", "--set inject.max_steps=200 --set inject.steps_per_pressure_step=100"},
      {"permeability", "compact.h5", ""},
  };
  const fs::path work = dir / "fuzz";
  fs::create_directories(work);
  std::printf("%-13s %6s %8s %7s %5s %5s %5s %6s\n", "stage", "edits", "refused", "failed", "ran",
              "late", "hang", "crash");
  int bad_total = 0;
  for (const Stage& st : stages) {
    std::map<std::string, int> count;
    for (int e = 0; e < edits; ++e) {
      const fs::path x = work / "x.h5";
      fs::remove_all(work);
      fs::create_directories(work);
      fs::copy_file(dir / st.input, x);
      const std::string what = edit(x.string(), rng);
      const fs::path log = work / "log.txt";
      std::string cmd = "cd " + work.string() + " && OPENBLAS_NUM_THREADS=1 timeout -s KILL 60 " +
                        bin + "/gouge-" + st.program + " --threads 1 --quiet --in " + x.string();
      if (st.program == "permeability")
        cmd += " --out k.csv";
      else
        cmd += " --config " + config + " --out out.h5 " + st.args;
      cmd += " > " + log.string() + " 2>&1";
      const int status = std::system(cmd.c_str());
      const int rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      const std::string out = read_text(log);
      std::string outcome;
      if (rc == 0)
        outcome = "ran";
      else if (rc == 1 && out.find("x.h5") != std::string::npos &&
               out.find(": error: ") != std::string::npos)
        outcome = "refused";
      else if (rc == 2 && out.find("numerical failure") != std::string::npos)
        outcome = "failed";
      else if (rc == 137)
        outcome = "hang";
      else if (rc == 1)
        outcome = "late"; // refused, but not naming the input: found after the run started
      else
        outcome = "crash";
      ++count[outcome];
      if (outcome == "hang" || outcome == "crash" || outcome == "late") {
        ++bad_total;
        std::printf("  %s %s: %s (exit %d): %s\n", st.program.c_str(), outcome.c_str(),
                    what.c_str(), rc, out.substr(0, 300).c_str());
      }
    }
    std::printf("%-13s %6d %8d %7d %5d %5d %5d %6d\n", st.program.c_str(), edits, count["refused"],
                count["failed"], count["ran"], count["late"], count["hang"], count["crash"]);
    std::fflush(stdout);
  }
  fs::remove_all(work);
  return bad_total == 0 ? 0 : 1;
}
