#include "io/stage_cli.hpp"

#include "core/errors.hpp"

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <dlfcn.h>
#include <filesystem>
#include <fstream>
#include <omp.h>

namespace gouge {

namespace {
std::atomic<bool> g_interrupt{false};
extern "C" void on_signal(int) {
  g_interrupt.store(true);
}
} // namespace

namespace {
/// One BLAS thread unless the user set OPENBLAS_NUM_THREADS: the per-step pressure solves
/// are small, and OpenBLAS threads on top of OpenMP's made them ~10x slower on 2 cores.
/// Looked up at run time, so nothing links against a particular BLAS.
void limit_blas_threads() {
  if (std::getenv("OPENBLAS_NUM_THREADS")) return;
  using SetThreads = void (*)(int);
  if (auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads")))
    set(1);
}
} // namespace

bool interrupt_requested() {
  return g_interrupt.load(std::memory_order_relaxed);
}

void require_input_file(const std::string& flag, const std::string& path) {
  if (path.empty()) throw UserError(flag + " is required");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw UserError(path + ": cannot open (" + flag + ")");
}

void prepare_output_path(const std::string& path, const std::string& input, bool create_dirs) {
  namespace fs = std::filesystem;
  if (path.empty()) throw UserError("--out is required");
  std::error_code ec;
  if (!input.empty() && fs::exists(input) && fs::equivalent(path, input, ec))
    throw UserError(path + ": --out must not be the --in file");
  fs::path parent = fs::absolute(path).parent_path();
  if (!fs::is_directory(parent)) {
    if (!create_dirs)
      throw UserError(path + ": output folder " + parent.string() + " does not exist");
    fs::create_directories(parent, ec);
    if (ec) throw UserError(path + ": cannot create folder " + parent.string());
  }
}

int run_stage(int argc, char** argv, const StageSpec& spec,
              const std::function<void(const StageOptions&)>& body) {
  CLI::App app{spec.description, spec.program};
  StageOptions o;
  if (spec.needs_config)
    app.add_option("--config", o.config, "scene config (TOML)")->required();
  else
    app.add_option("--config", o.config, "scene config (TOML)");
  if (spec.needs_in) app.add_option("--in", o.in, "input checkpoint (HDF5)")->required();
  if (spec.needs_out) app.add_option("--out", o.out, "output checkpoint (HDF5)")->required();
  app.add_option("--set", o.set, "override a config key: section.key=value (repeatable)");
  app.add_option("--threads", o.threads, "OpenMP threads (default: all cores)")
      ->check(CLI::Range(0, 1024));
  app.add_flag("--quiet", o.quiet, "no progress lines");
  if (spec.has_resume)
    app.add_flag("--resume", o.resume, "continue from the newest resumable checkpoint");
  if (spec.extra_flags) spec.extra_flags(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: %s (see --help)\n", spec.program.c_str(), e.what());
    return kExitUserError;
  }
  if (o.threads > 0) omp_set_num_threads(o.threads);
  limit_blas_threads();
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    if (spec.needs_config) require_input_file("--config", o.config);
    if (spec.needs_in) require_input_file("--in", o.in);
    body(o);
    return kExitOk;
  } catch (const UserError& e) {
    std::fprintf(stderr, "%s: error: %s\n", spec.program.c_str(), e.what());
    return kExitUserError;
  } catch (const NumericalError& e) {
    std::fprintf(stderr, "%s: numerical failure: %s\n", spec.program.c_str(), e.what());
    return kExitNumericalError;
  } catch (const Interrupted& e) {
    std::fprintf(stderr, "%s: interrupted: %s\n", spec.program.c_str(), e.what());
    return kExitInterrupted;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: internal error: %s\n", spec.program.c_str(), e.what());
    return kExitNumericalError;
  }
}

} // namespace gouge
