#include "bench_scene.hpp"

#include "dem/plate_glue.hpp"
#include "dem/time_step.hpp"
#include "packings.hpp"

#include <cstdio>
#include <cstdlib>

namespace gouge::testing {

BenchScene load_bench_scene(const std::string& checkpoint, const std::string& config) {
  BenchScene b{
      load_scene_config(
          config.empty() ? std::string(GOUGE_SOURCE_DIR) + "/configs/paper.toml" : config, {}),
      {},
      {}};
  b.scene = read_checkpoint(checkpoint, &b.info, {"compact", "shear", "inject"});
  const SceneConfig& cfg = b.config;
  b.scene.clock.dt = choose_time_step(b.scene.particles, cfg.material.contact_modulus,
                                      cfg.time.step_factor, cfg.time.allow_unstable_step, cfg.file);
  if (b.info.stage == "compact") glue_to_plates(b.scene, cfg.shear.glue_distance);
  return b;
}

Scene checkpoint_or_dense_packing(const char* checkpoint, const char* program) {
  if (checkpoint && checkpoint[0] != 0) {
    CheckpointInfo info;
    Scene scene = read_checkpoint(checkpoint, &info, {});
    std::printf("%s: %s (stage %s, step %lld)\n  %s\n", program, checkpoint, info.stage.c_str(),
                static_cast<long long>(info.step), thread_environment().c_str());
    return scene;
  }
  pfv::testing::RandomPackingSpec spec;
  spec.count = 12000;
  spec.cell = 2.3e-3;
  std::printf("%s: generated dense packing\n  %s\n", program, thread_environment().c_str());
  return pfv::testing::random_packing(spec);
}

std::string thread_environment() {
  std::string line;
  for (const char* name : {"OMP_WAIT_POLICY", "GOMP_SPINCOUNT", "OPENBLAS_NUM_THREADS"}) {
    const char* value = std::getenv(name);
    line += (line.empty() ? "" : " ") + std::string(name) + "=" + (value ? value : "(unset)");
  }
  return line;
}

} // namespace gouge::testing
