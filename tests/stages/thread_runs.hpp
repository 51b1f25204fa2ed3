// Runs a stage program once with 1 and once with 2 threads on the same input,
// every parallel loop on its parallel path (small scenes), and reads both outputs.
#pragma once

#include "../support/stage_runner.hpp"
#include "io/checkpoint.hpp"

#include <gtest/gtest.h>

#include <string>

namespace gouge::testing {

struct ThreadRuns {
  Scene one, two; ///< the outputs on 1 and on 2 threads
  CheckpointInfo one_info, two_info;
};

/// The outputs of `stage` run with `args` on 1 and on 2 threads (empty if a run failed,
/// with a test failure recorded).
inline ThreadRuns run_on_one_and_two_threads(const std::string& stage, const std::string& args,
                                             const std::string& scratch) {
  const auto dir = scratch_dir(scratch);
  setenv("GOUGE_MIN_PARALLEL_ITEMS", "1", 1); // small scene, every loop on its parallel path
  setenv("OMP_WAIT_POLICY", "passive", 1);    // tests run side by side: do not spin
  setenv("OPENBLAS_NUM_THREADS", "1", 1);     // as the Makefile runs the programs
  bool ok = true;
  for (int t : {1, 2}) {
    const RunResult r = run_program(stage,
                                    args + " --threads " + std::to_string(t) + " --out " +
                                        (dir / ("t" + std::to_string(t) + ".h5")).string(),
                                    dir);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    ok = ok && r.exit_code == 0;
  }
  unsetenv("GOUGE_MIN_PARALLEL_ITEMS");
  unsetenv("OMP_WAIT_POLICY");
  ThreadRuns runs;
  if (!ok) return runs;
  runs.one = read_checkpoint((dir / "t1.h5").string(), &runs.one_info, {});
  runs.two = read_checkpoint((dir / "t2.h5").string(), &runs.two_info, {});
  return runs;
}

} // namespace gouge::testing
