// Verlet neighbour list with a cell-list build, periodic in x and z. A pair is a
// candidate when its gap is below the skin; the list is rebuilt only when the two
// largest displacements since the last build (particles or plates) add up to the
// skin, so no contact can appear unseen in between.
#pragma once

#include "core/scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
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

  // needs_rebuild in parts, for a caller that reads the positions in a loop of its own:
  // built_for, then displacement2 of every particle kept by keep_two_largest per thread
  // in displacement_scratch, then exceeds_skin on the per-thread pairs. The same
  // decision as needs_rebuild.

  /// True when a list was built for scene's particle count.
  bool built_for(const Scene& scene) const {
    return built_ && reference_positions_.size() == scene.particles.size();
  }
  /// Squared displacement of particle p, now at x, since the build (shortest image along x
  /// and z; inverse = 1 / size). Component by component: through Vec3 temporaries GCC
  /// stores x and z apart and reloads them as a pair, a store-forwarding stall per particle.
  double displacement2(std::size_t p, const Vec3& x, const Vec3& inverse, const Vec3& size) const {
    const Vec3& b = reference_positions_[p];
    double dx = x.x() - b.x(), dz = x.z() - b.z();
    const double dy = x.y() - b.y();
    dx -= size.x() * std::nearbyint(dx * inverse.x());
    dz -= size.z() * std::nearbyint(dz * inverse.z());
    return (dx * dx + dy * dy) + dz * dz;
  }
  /// The positions at the list's build, per particle (for a caller that forms
  /// displacement2 several particles at a time; valid while built_for holds).
  const Vec3* reference_positions() const { return reference_positions_.data(); }
  /// Per-thread slots, zeroed, for the two largest squared displacements of each of
  /// `team` threads (the search's own scratch: valid until the next call).
  std::array<double, 2>* displacement_scratch(int team) const {
    largest_.assign(team, {0.0, 0.0}); // no allocation after the first step
    return largest_.data();
  }
  /// Keeps the two largest values seen (first >= second).
  static void keep_two_largest(double d, double& first, double& second) {
    if (d > second) {
      second = std::min(d, first);
      first = std::max(d, first);
    }
  }
  /// From the two largest squared displacements of each of `count` particle ranges and the
  /// plates' moves: true when the two largest displacements add up to the skin.
  bool exceeds_skin(const std::array<double, 2>* largest2, int count, const Scene& scene) const;

  /// Candidate pairs sorted by (i, j): particle pairs (j > i) and plate pairs
  /// (j = kBottomPlateIndex / kTopPlateIndex). Pairs of particles glued to the same plate,
  /// and glued particles with their own plate, are left out (they move rigidly together).
  /// Deterministic whatever the thread count.
  void build(const Scene& scene, std::vector<std::pair<std::int32_t, std::int32_t>>& pairs);

  std::int64_t builds() const { return builds_; }

private:
  NeighbourSearchParams params_;
  std::vector<Vec3> reference_positions_;
  mutable std::vector<std::array<double, 2>> largest_; ///< displacement_scratch's slots
  /// build's scratch, kept for the next build: the pairs each thread found, and where each
  /// particle's pairs start.
  std::vector<std::vector<std::pair<std::int32_t, std::int32_t>>> found_;
  std::vector<std::int32_t> pair_start_;
  double reference_plate_y_[2] = {0, 0};
  bool built_ = false;
  std::int64_t builds_ = 0;
};

} // namespace gouge
