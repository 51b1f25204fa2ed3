// The checkpoints gouge-post analyses: the paths given, where a folder or the
// inject stage's output stands for its injection snapshots (<stem>-start.h5,
// <stem>-creep-<kPa>kPa.h5 by pressure, <stem>-rupture.h5), all read before
// anything is written.
#pragma once

#include "io/checkpoint.hpp"

#include <string>
#include <vector>

namespace gouge::post {

struct PostInput {
  std::string path;
  std::string name; ///< file stem, the prefix of this checkpoint's outputs
  Scene scene;
  CheckpointInfo info;
};

/// Expands folders and inject outputs into their snapshot series. Throws UserError
/// when a path is missing or a folder holds no snapshots.
std::vector<std::string> resolve_inputs(const std::vector<std::string>& given);

/// Reads every checkpoint; throws UserError for an unreadable one or two with one name.
std::vector<PostInput> load_inputs(const std::vector<std::string>& paths);

} // namespace gouge::post
