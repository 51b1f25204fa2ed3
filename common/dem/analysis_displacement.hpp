// Particle displacement between two snapshots of the same sample, matched by
// particle id, as the shortest periodic image (valid while no particle moved
// more than half a period between them). Pure function; no I/O.
#pragma once

#include "core/scene.hpp"

#include <vector>

namespace gouge {

/// Per particle of `current` (index order), its displacement since `reference`, m.
/// Throws UserError naming the first id of `current` missing from `reference`.
std::vector<Vec3> displacement_since(const Scene& reference, const Scene& current);

} // namespace gouge
