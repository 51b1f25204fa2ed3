// The largest overlap of an input packing, relative to the smaller radius of the pair.
// A DEM step turns an overlap δ into a force k_n δ at once: a packing with overlaps of a
// sizeable fraction of a radius (a hand-made or rescaled input) would blow up in the
// first steps, so the stages refuse it with a clear error instead.
#pragma once

#include "core/scene.hpp"

#include <string>

namespace gouge {

struct LargestOverlap {
  double ratio = 0;    ///< δ / min(r_i, r_j); 0 when nothing overlaps
  std::int64_t i = -1; ///< particle id
  std::int64_t j = -1; ///< particle id, or kBottomPlateIndex / kTopPlateIndex
};

/// Over all particle pairs (periodic images included) and particle-plate pairs, through a
/// cell list (O(N)). Every pair counts, glued ones included (glued particles keep the
/// small overlaps they had when glued; a larger one is a damaged input).
LargestOverlap largest_overlap(const Scene& scene);

/// Throws UserError naming `input` and the pair when the largest overlap exceeds
/// `max_ratio` (the config key `key` sets it).
void refuse_large_overlaps(const Scene& scene, double max_ratio, const std::string& input,
                           const std::string& key);

/// Volume of the spheres over the volume between the plates (gap x cell area).
double solid_fraction(const Scene& scene);

/// The least solid fraction a stage accepts: half the least [sample] initial_solid_fraction.
inline constexpr double kMinSolidFraction = 0.005;

/// Throws UserError naming `input` unless the solid fraction is within
/// kMinSolidFraction .. 1, then refuse_large_overlaps.
void refuse_implausible_packing(const Scene& scene, double max_ratio, const std::string& input,
                                const std::string& key);

} // namespace gouge
