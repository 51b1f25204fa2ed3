#include "io/stage_io.hpp"

#include "core/errors.hpp"
#include "core/sha256.hpp"
#include "dem/overlap_check.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fnmatch.h>
#include <fstream>
#include <sstream>

namespace gouge {

std::string resume_path(const std::string& out) {
  return sibling_path(out, "-resume", ".h5");
}
std::string failure_path(const std::string& out) {
  return sibling_path(out, "-failed", ".h5");
}

namespace {
std::string file_sha256(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream bytes;
  bytes << f.rdbuf();
  return sha256_hex(bytes.str());
}
} // namespace

std::vector<std::string> stage_siblings(const std::string& stage) {
  if (stage.empty() || stage == "generate") return {};
  std::vector<std::string> s = {"-resume.h5", "-failed.h5", ".csv"};
  if (stage == "inject")
    for (const char* snapshot : {"-start.h5", "-creep-*.h5", "-rupture.h5"}) {
      s.push_back(snapshot);
      s.push_back(std::string(snapshot) + kPendingSuffix);
    }
  return s;
}

StageInput open_stage(const StageOptions& o, const std::vector<std::string>& accepted,
                      const std::string& stage) {
  StageInput s;
  const OutputFiles outputs{{o.in}, stage_siblings(stage), ".h5", "--out"};
  // The output path first: a bad --out is found before the input is even read.
  check_output_path(o.out, outputs);
  s.config = load_scene_config(o.config, o.set);
  const std::string in_sha = accepted.empty() ? "" : file_sha256(o.in);
  if (o.resume) {
    const std::string path = resume_path(o.out);
    if (!std::filesystem::exists(path))
      throw UserError(path + ": no resumable checkpoint to --resume from");
    s.scene = read_checkpoint(path, &s.input_info, {stage});
    if (s.input_info.config_sha256 != s.config.sha256)
      throw UserError(path + ": was written with a different config (config_sha256 differs); "
                             "resume with the same --config and --set");
    const auto recorded = s.input_info.labels.find("input_sha256");
    if (recorded != s.input_info.labels.end() && recorded->second != in_sha)
      throw UserError(path + ": was started from another --in than " + o.in +
                      " (input_sha256 differs); resume with the same --in");
  } else if (!accepted.empty()) {
    s.scene = read_checkpoint(o.in, &s.input_info, accepted);
    refuse_implausible_packing(s.scene, s.config.time.max_overlap_ratio, o.in,
                               "[time] max_overlap_ratio");
  }
  s.input_sha256 = in_sha;
  prepare_output_path(o.out, outputs, true);
  return s;
}

namespace {
/// The files in the output's folder whose names match <stem><pattern>, sorted.
std::vector<std::filesystem::path> siblings_matching(const std::string& out,
                                                     const std::string& pattern) {
  namespace fs = std::filesystem;
  const fs::path p(out);
  const fs::path folder = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  const std::string glob = p.stem().string() + pattern;
  std::vector<fs::path> found;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec))
    if (e.is_regular_file(ec) && ::fnmatch(glob.c_str(), e.path().filename().c_str(), 0) == 0)
      found.push_back(e.path());
  std::sort(found.begin(), found.end());
  return found;
}
} // namespace

std::string pending_path(const std::string& path) {
  return path + kPendingSuffix;
}

std::vector<std::string> pending_snapshots(const std::string& out) {
  std::vector<std::string> names;
  for (const auto& f : siblings_matching(out, std::string("-*.h5") + kPendingSuffix)) {
    const std::string name = f.filename().string();
    names.push_back(name.substr(0, name.size() - std::string(kPendingSuffix).size()));
  }
  return names;
}

void discard_pending_snapshots(const std::string& out) {
  for (const auto& f : siblings_matching(out, std::string("-*.h5") + kPendingSuffix))
    std::filesystem::remove(f);
}

void publish_snapshots(const std::string& out, const std::vector<std::string>& patterns) {
  namespace fs = std::filesystem;
  const std::vector<std::string> fresh = pending_snapshots(out);
  const fs::path folder = fs::path(out).parent_path();
  // The last finished run's snapshots that this run did not write go: the set is one run's.
  for (const std::string& pattern : patterns)
    for (const auto& f : siblings_matching(out, pattern))
      if (std::find(fresh.begin(), fresh.end(), f.filename().string()) == fresh.end())
        fs::remove(f);
  for (const std::string& name : fresh) {
    const std::string final_path = (folder / name).string();
    if (std::rename(pending_path(final_path).c_str(), final_path.c_str()) != 0)
      throw UserError(final_path + ": cannot rename " + pending_path(final_path) +
                      " into place: " + std::strerror(errno));
  }
}

CheckpointInfo output_info(const StageInput& in, const std::string& stage) {
  CheckpointInfo info = output_info(in.config, stage);
  if (!in.input_sha256.empty()) info.labels["input_sha256"] = in.input_sha256;
  return info;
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
