#include "io/stage_cli.hpp"

#include "core/errors.hpp"
#include "core/parallel.hpp"

#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <dlfcn.h>
#include <fcntl.h>
#include <filesystem>
#include <fnmatch.h>
#include <fstream>
#include <hdf5.h>
#include <omp.h>
#include <pthread.h>
#include <thread>
#include <unistd.h>

namespace gouge {

namespace {
std::atomic<bool> g_interrupt{false};

void install_handler(int sig);
/// Sets the flag and re-arms itself: a library may have reinstalled it as a one-shot
/// handler (GKlib, inside METIS, saves and restores handlers with SysV signal(), i.e.
/// SA_RESETHAND), and a second SIGTERM must not then fall through to the default action.
extern "C" void on_signal(int sig) {
  g_interrupt.store(true);
  install_handler(sig); // sigaction is async-signal-safe
}
void install_handler(int sig) {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(sig, &sa, nullptr);
}

/// SIGINT and SIGTERM are blocked in the main thread before any other thread of ours
/// exists (OpenMP's team, the pressure solve's), so every thread inherits the mask, and
/// one thread takes them with sigwait. Then no handler a library installs on the way
/// (GKlib's, that longjmps out of METIS) ever runs for them, whatever the disposition
/// is at the time, and the signal never interrupts a checkpoint write half way.
/// The handler stays installed too, for a thread a library created before main.
void catch_interrupts() {
  install_handler(SIGINT);
  install_handler(SIGTERM);
  // A file size limit (ulimit -f) then fails the write (EFBIG) with a message, instead of
  // killing the process half way through it.
  std::signal(SIGXFSZ, SIG_IGN);
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::thread([set] {
    for (;;) {
      int sig = 0;
      if (sigwait(&set, &sig) == 0) g_interrupt.store(true);
    }
  }).detach();
}
} // namespace

void request_interrupt_for_test() {
  ::kill(::getpid(), SIGINT);
  // The signal thread sets the flag as soon as the signal is delivered: wait for it, so a
  // test interrupt is at the step asked for.
  for (int k = 0; k < 5000 && !interrupt_requested(); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

bool interrupt_requested() {
  return g_interrupt.load(std::memory_order_relaxed);
}

void require_input_file(const std::string& flag, const std::string& path) {
  if (path.empty()) throw UserError(flag + " is required");
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw UserError(path + ": cannot open: is a folder (" + flag + ")");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw UserError(path + ": cannot open (" + flag + ")");
}

namespace {
/// Folders prepare_output_path created in this process: removed again, when still empty,
/// if the run ends with a user error (nothing written means no folder either).
std::vector<std::string> g_created_folders;

bool matches(const std::string& name, const std::string& pattern) {
  return ::fnmatch(pattern.c_str(), name.c_str(), FNM_PERIOD) == 0;
}
} // namespace

void check_output_path(const std::string& path, const OutputFiles& files) {
  namespace fs = std::filesystem;
  const std::string flag = files.flag.empty() ? "--out" : files.flag;
  if (path.empty()) throw UserError(flag + " is required (an empty name was given)");
  std::error_code ec;
  if (path.back() == '/' || fs::is_directory(path, ec))
    throw UserError(path + ": " + flag + " names a folder; give a file name" +
                    (files.extension.empty() ? "" : " ending in " + files.extension));
  const fs::path p(path);
  if (!files.extension.empty() && p.extension() != files.extension)
    throw UserError(path + ": " + flag + " must end in " + files.extension +
                    (files.extension == ".h5"
                         ? " (the stage writes its time series beside it as <name>.csv)"
                         : ""));
  // Every file the run may write: the output and its siblings (resume, failed, snapshots, CSV).
  const fs::path folder = fs::absolute(p).parent_path();
  std::vector<std::string> patterns = {p.filename().string()};
  for (const std::string& suffix : files.siblings)
    patterns.push_back(p.stem().string() + suffix);
  for (const std::string& input : files.inputs) {
    if (input.empty() || !fs::exists(input, ec)) continue;
    const fs::path in = fs::absolute(input);
    if (fs::equivalent(path, input, ec))
      throw UserError(path + ": " + flag + " must not be the input file " + input);
    if (!fs::is_directory(folder, ec) || !fs::equivalent(in.parent_path(), folder, ec)) continue;
    for (const std::string& pattern : patterns)
      if (matches(in.filename().string(), pattern))
        throw UserError(path + ": this run would overwrite its input " + input + " (it writes " +
                        pattern + " beside " + flag + "); choose another " + flag);
  }
}

void prepare_output_path(const std::string& path, const OutputFiles& files, bool create_dirs) {
  namespace fs = std::filesystem;
  check_output_path(path, files);
  const fs::path parent = fs::absolute(path).parent_path();
  std::error_code ec;
  if (!fs::is_directory(parent, ec)) {
    if (!create_dirs)
      throw UserError(path + ": output folder " + parent.string() + " does not exist");
    // The first folder that does not exist yet is the one to remove again on a user error.
    fs::path first = parent;
    while (first.has_parent_path() && first.parent_path() != first &&
           !fs::exists(first.parent_path(), ec))
      first = first.parent_path();
    fs::create_directories(parent, ec);
    if (ec)
      throw UserError(path + ": cannot create folder " + parent.string() + ": " + ec.message());
    g_created_folders.push_back(first.string());
  }
  // Writable? Found now, not after the run: create and remove a probe file.
  const std::string probe = (parent / (".gouge-probe-" + std::to_string(::getpid()))).string();
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0)
    throw UserError(path + ": cannot write in folder " + parent.string() + ": " +
                    std::strerror(errno));
  ::close(fd);
  ::unlink(probe.c_str());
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
    return spec.user_error_exit;
  }
  if (o.threads > 0) omp_set_num_threads(o.threads);
  limit_blas_threads();
  catch_interrupts();
  // No HDF5 clean-up at exit: every file is closed where it is written, and after a write
  // that failed half way (disk full) the library's exit handler crashes on the file it
  // could not close. Must come before any other HDF5 call.
  H5dont_atexit();
  try {
    // A --config given to a program that does not need one is checked all the same.
    if (spec.needs_config || !o.config.empty()) require_input_file("--config", o.config);
    if (spec.needs_in) require_input_file("--in", o.in);
    body(o);
    return kExitOk;
  } catch (const UserError& e) {
    for (const std::string& folder : g_created_folders) {
      std::error_code ec;
      if (std::filesystem::is_empty(folder, ec)) std::filesystem::remove(folder, ec);
    }
    std::fprintf(stderr, "%s: error: %s\n", spec.program.c_str(), e.what());
    return spec.user_error_exit;
  } catch (const ExitStatus& e) {
    std::fprintf(stderr, "%s: %s\n", spec.program.c_str(), e.what());
    return e.code;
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
