#include "io/stage_io.hpp"

#include "core/errors.hpp"

#include <filesystem>

namespace gouge {

std::string resume_path(const std::string& out) {
  return sibling_path(out, "-resume", ".h5");
}
std::string failure_path(const std::string& out) {
  return sibling_path(out, "-failed", ".h5");
}

StageInput open_stage(const StageOptions& o, const std::vector<std::string>& accepted,
                      const std::string& stage) {
  StageInput s;
  s.config = load_scene_config(o.config, o.set);
  if (o.resume) {
    const std::string path = resume_path(o.out);
    if (!std::filesystem::exists(path))
      throw UserError(path + ": no resumable checkpoint to --resume from");
    s.scene = read_checkpoint(path, &s.input_info, {stage});
    if (s.input_info.config_sha256 != s.config.sha256)
      throw UserError(path + ": was written with a different config (config_sha256 differs); "
                             "resume with the same --config and --set");
  } else if (!accepted.empty()) {
    s.scene = read_checkpoint(o.in, &s.input_info, accepted);
  }
  if (!o.out.empty()) prepare_output_path(o.out, o.in, true);
  return s;
}

CheckpointInfo output_info(const SceneConfig& config, const std::string& stage) {
  CheckpointInfo info;
  info.stage = stage;
  info.config_toml = config.text;
  info.config_sha256 = config.sha256;
  std::string overrides;
  for (const auto& o : config.overrides)
    overrides += (overrides.empty() ? "" : "\n") + o;
  info.labels["config_overrides"] = overrides;
  info.labels["config_file"] = config.file;
  return info;
}

std::string sibling_path(const std::string& out, const std::string& suffix,
                         const std::string& ext) {
  std::filesystem::path p(out);
  return (p.parent_path() / (p.stem().string() + suffix + ext)).string();
}

} // namespace gouge
