#include "post_inputs.hpp"

#include "core/errors.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>

namespace gouge::post {

namespace fs = std::filesystem;

namespace {

/// The snapshots of an inject output with stem `stem` in `dir`, in test order.
std::vector<std::string> snapshots_of(const fs::path& dir, const std::string& stem) {
  std::vector<std::string> out;
  const fs::path start = dir / (stem + "-start.h5");
  if (!fs::exists(start)) return out;
  out.push_back(start.string());
  std::vector<std::pair<double, std::string>> creep;
  const std::string prefix = stem + "-creep-", suffix = "kPa.h5";
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string f = e.path().filename().string();
    if (f.size() > prefix.size() + suffix.size() && f.starts_with(prefix) && f.ends_with(suffix))
      creep.emplace_back(std::atof(f.substr(prefix.size()).c_str()), e.path().string());
  }
  std::sort(creep.begin(), creep.end());
  for (const auto& c : creep)
    out.push_back(c.second);
  const fs::path rupture = dir / (stem + "-rupture.h5");
  if (fs::exists(rupture)) out.push_back(rupture.string());
  return out;
}

} // namespace

std::vector<std::string> resolve_inputs(const std::vector<std::string>& given) {
  std::vector<std::string> out;
  for (const std::string& g : given) {
    const fs::path p(g);
    if (fs::is_directory(p)) {
      std::vector<std::string> stems;
      for (const auto& e : fs::directory_iterator(p)) {
        const std::string f = e.path().filename().string();
        if (f.ends_with("-start.h5")) stems.push_back(f.substr(0, f.size() - 9));
      }
      std::sort(stems.begin(), stems.end());
      if (stems.empty())
        throw UserError(g + ": no injection snapshots (*-start.h5) in this folder");
      for (const auto& s : stems)
        for (auto& f : snapshots_of(p, s))
          out.push_back(f);
    } else if (fs::exists(p)) {
      auto snaps = snapshots_of(p.parent_path().empty() ? fs::path(".") : p.parent_path(),
                                p.stem().string());
      if (snaps.empty())
        out.push_back(g);
      else
        out.insert(out.end(), snaps.begin(), snaps.end());
    } else {
      throw UserError(g + ": cannot open (--in)");
    }
  }
  return out;
}

std::vector<PostInput> load_inputs(const std::vector<std::string>& paths) {
  std::vector<PostInput> inputs;
  std::set<std::string> names;
  for (const std::string& path : paths) {
    PostInput in;
    in.path = path;
    in.name = fs::path(path).stem().string();
    if (!names.insert(in.name).second)
      throw UserError(path + ": another input has the name " + in.name +
                      " (its outputs would overwrite each other)");
    in.scene = read_checkpoint(path, &in.info, {});
    inputs.push_back(std::move(in));
  }
  // Checkpoints of one stage must come from one run (the same config and the same input:
  // stage_io.hpp's run identity), or the figures would mix two runs without a word.
  auto label = [](const PostInput& in, const std::string& key) {
    const auto it = in.info.labels.find(key);
    return it == in.info.labels.end() ? std::string() : it->second;
  };
  for (const PostInput& in : inputs)
    for (const PostInput& first : inputs) {
      if (&first == &in) break;
      if (first.info.stage != in.info.stage) continue;
      const char* differs = first.info.config_sha256 != in.info.config_sha256 ? "config_sha256"
                            : label(first, "input_sha256") != label(in, "input_sha256")
                                ? "input_sha256"
                                : nullptr;
      if (differs)
        throw UserError(in.path + ": from another " + in.info.stage + " run than " + first.path +
                        " (attribute " + differs + " differs); give the checkpoints of one run");
      break;
    }
  return inputs;
}

} // namespace gouge::post
