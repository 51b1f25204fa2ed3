// Threading policy. Loops over fewer items than min_parallel_items() run on one thread:
// below it the cost of waking and joining the team exceeds the work, and oversubscribed
// threads (tests running side by side) spin. Results never depend on it: every parallel
// loop writes per item and gathers in a fixed order. The environment variable
// GOUGE_MIN_PARALLEL_ITEMS overrides it (tests set 1 to run small scenes on all paths).
#pragma once

#include <cstddef>

namespace gouge {
std::ptrdiff_t min_parallel_items();

/// One BLAS thread unless the user set OPENBLAS_NUM_THREADS: the per-step pressure solves
/// are small, and OpenBLAS threads on top of OpenMP's made them ~10x slower on 2 cores
/// (a benchmark without this took 220-267 ms per coupled step where 26 ms was its figure).
/// Every program calls it first, stages (run_stage) and benchmarks alike, so a shell
/// that leaves the variable unset changes no figure. Looked up at run time, so nothing
/// links against a particular BLAS.
void limit_blas_threads();

/// First item of thread t's share when n items are split evenly among `threads`
/// (t = threads gives n).
inline std::ptrdiff_t even_share_start(std::ptrdiff_t n, int t, int threads) {
  return n * t / threads;
}
} // namespace gouge
