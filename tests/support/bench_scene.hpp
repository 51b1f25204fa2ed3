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

} // namespace gouge::testing
