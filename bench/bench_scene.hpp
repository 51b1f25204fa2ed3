// The starting state of the step benchmarks: a checkpoint and its scene config, with the
// time step of [time] and, from a compacted checkpoint, the plate glue of the shear stage
// (as gouge-shear does), so that every benchmark times the scene a stage would run.
#pragma once

#include "config/scene_config.hpp"
#include "core/scene.hpp"
#include "io/checkpoint.hpp"

#include <string>

namespace gouge::testing {

struct BenchScene {
  SceneConfig config;
  CheckpointInfo info;
  Scene scene;
};

/// `config` empty: configs/paper.toml.
BenchScene load_bench_scene(const std::string& checkpoint, const std::string& config);

/// The fluid benchmarks' packing: the checkpoint's scene, or (path null or empty) a
/// generated dense packing of 12,000 spheres in the paper's 2.3 mm cell; prints
/// which, headed by the program's name.
Scene checkpoint_or_dense_packing(const char* checkpoint, const char* program);

/// The environment that sets how the benchmark's threads wait and how many BLAS
/// threads it has, as one line ("OMP_WAIT_POLICY=PASSIVE GOMP_SPINCOUNT=(unset) ..."):
/// on this kind of VM a coupled step ran 20% slower with PASSIVE than with the default
/// policy (README, cost section), so the figures are only comparable with it printed
/// beside them.
std::string thread_environment();

} // namespace gouge::testing
