// Verlet neighbour list with a cell-list build, periodic in x and z. A pair is a
// candidate when its gap is below the skin; the list is rebuilt only when the two
// largest displacements since the last build (particles or plates) add up to the
// skin, so no contact can appear unseen in between.
#pragma once

#include "core/scene.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace gouge {

struct NeighbourSearchParams {
  double skin = 0; ///< m; a candidate pair has a gap below this
};

class NeighbourSearch {
public:
  explicit NeighbourSearch(NeighbourSearchParams params) : params_(params) {}

  /// True when the list must be rebuilt before computing forces on scene's positions.
  bool needs_rebuild(const Scene& scene) const;

  /// Candidate pairs sorted by (i, j): particle pairs (j > i) and plate pairs
  /// (j = kBottomPlateIndex / kTopPlateIndex). Pairs of particles glued to the same plate,
  /// and glued particles with their own plate, are left out (they move rigidly together).
  /// Deterministic whatever the thread count.
  void build(const Scene& scene, std::vector<std::pair<std::int32_t, std::int32_t>>& pairs);

  std::int64_t builds() const { return builds_; }

private:
  NeighbourSearchParams params_;
  std::vector<Vec3> reference_positions_;
  mutable std::vector<std::array<double, 2>> largest_; ///< needs_rebuild's per-thread scratch
  double reference_plate_y_[2] = {0, 0};
  bool built_ = false;
  std::int64_t builds_ = 0;
};

} // namespace gouge
