#include "effects/stage_loop.hpp"

#include "core/errors.hpp"
#include "dem/observables.hpp"
#include "io/progress.hpp"
#include "io/stage_cli.hpp"
#include "io/stage_io.hpp"

#include <chrono>
#include <csignal>
#include <cstdlib>

namespace gouge {

namespace {
std::int64_t stage_start(Scene& scene, const std::string& stage, bool resuming) {
  auto& g = scene.state["stage"];
  auto& name = g["start_step"];
  auto& which = g["stage_hash"];
  // The stage's start is kept with a tag of its name, so that a later stage starts afresh.
  std::int64_t tag = 1469598103; // FNV-1a of the name, 31 bits: stable across platforms
  for (unsigned char ch : stage)
    tag = ((tag ^ ch) * 16777619) & 0x7fffffff;
  if (!resuming || name.integer.size() != 1 || which.integer.size() != 1 ||
      which.integer[0] != tag) {
    name.integer = {scene.clock.step};
    which.integer = {tag};
  }
  return name.integer[0];
}
} // namespace

StageLoopSettings stage_loop_settings(const std::string& stage, const StageOptions& o,
                                      const OutputParams& output, std::int64_t max_steps,
                                      std::int64_t checkpoint_every, std::int64_t check_interval) {
  StageLoopSettings ls;
  ls.stage = stage;
  ls.out = o.out;
  ls.max_steps = max_steps;
  ls.csv_interval = output.csv_interval;
  ls.check_interval = check_interval > 0 ? check_interval : output.csv_interval;
  ls.checkpoint_every = checkpoint_every;
  ls.quiet = o.quiet;
  ls.resuming = o.resume;
  ls.progress_interval = output.progress_interval;
  return ls;
}

StageOutcome run_stage_loop(Simulation& sim, TimeSeries& series, const StageLoopSettings& s,
                            const CheckpointInfo& info, const StageHooks& hooks) {
  Scene& scene = sim.scene();
  const std::int64_t start = stage_start(scene, s.stage, s.resuming);
  Progress progress(s.stage, s.max_steps, s.quiet, s.progress_interval);
  auto write_state = [&](const std::string& path, const std::string& kind) {
    sim.save_state();
    series.save(scene);
    CheckpointInfo i = info;
    i.labels["checkpoint_kind"] = kind;
    write_checkpoint(path, scene, i);
  };
  auto since_start = [&] { return scene.clock.step - start; };
  if (series.rows() == 0) series.add_row(hooks.row(scene));
  auto last_csv = std::chrono::steady_clock::now();
  // Tests of interruption: GOUGE_TEST_INTERRUPT_STEP=k sends this process SIGINT before
  // step k of the stage, through the real handler (a deterministic Ctrl-C); with
  // GOUGE_TEST_INTERRUPT_LOOP=name, only in the loop of that name (a stage of two loops,
  // like inject's relaxation and pressure steps, counts each from its own start).
  const char* env = std::getenv("GOUGE_TEST_INTERRUPT_STEP");
  const char* loop = std::getenv("GOUGE_TEST_INTERRUPT_LOOP");
  const bool this_loop = !loop || !*loop || s.stage == loop;
  const std::int64_t k_interrupt_at = env && *env && this_loop ? std::atoll(env) : -1;
  try {
    while (true) {
      if (s.max_steps > 0 && since_start() >= s.max_steps) {
        progress.finish(since_start(), scene.clock.time, "max_steps reached");
        return StageOutcome::MaxSteps;
      }
      if (k_interrupt_at >= 0 && since_start() == k_interrupt_at) request_interrupt_for_test();
      if (interrupt_requested()) {
        write_state(resume_path(s.out), "resumable");
        throw Interrupted("at step " + std::to_string(scene.clock.step) +
                          "; resumable checkpoint " + resume_path(s.out) +
                          " (rerun with --resume)");
      }
      sim.step();
      // Every step (O(N), shared by the threads, about 2% of a dry step): an unstable run grows by
      // orders of magnitude per step, and one step more would hand non-finite or absurd
      // positions to the neighbour search and the mesh.
      check_finite(scene, s.max_speed);
      if (hooks.each_step) hooks.each_step(scene);
      const std::int64_t k = since_start();
      if (k % s.csv_interval == 0) {
        series.add_row(hooks.row(scene));
        // Long runs: the CSV beside the output grows as the run goes (atomic rewrites).
        const auto now = std::chrono::steady_clock::now();
        if (now - last_csv > std::chrono::seconds(10)) {
          series.write_csv(sibling_path(s.out, "", ".csv"));
          last_csv = now;
        }
      }
      if (k % s.check_interval == 0) {
        if (hooks.done(scene)) {
          if (k % s.csv_interval != 0) series.add_row(hooks.row(scene));
          progress.finish(k, scene.clock.time, hooks.status ? hooks.status(scene) : "");
          return StageOutcome::Done;
        }
      }
      if (s.checkpoint_every > 0 && k % s.checkpoint_every == 0)
        write_state(resume_path(s.out), "resumable");
      progress.update(k, scene.clock.time,
                      hooks.status && progress.due() ? hooks.status(scene) : "");
    }
  } catch (const NumericalError& e) {
    try {
      write_state(failure_path(s.out), "diagnostic");
    } catch (const std::exception&) {
    }
    throw NumericalError(std::string(e.what()) + "; diagnostic checkpoint " + failure_path(s.out));
  }
}

} // namespace gouge
