#include "dem/overlap_check.hpp"

#include "core/errors.hpp"
#include "dem/neighbour_search.hpp"

#include <algorithm>
#include <cstdio>

namespace gouge {

LargestOverlap largest_overlap(const Scene& scene) {
  const auto& P = scene.particles;
  LargestOverlap worst;
  if (P.size() == 0) return worst;
  // Every pair, glued ones included: the search leaves out the pairs of one plate's glued
  // particles (they exert no force on each other), but a glued pair that overlaps is a
  // damaged input all the same. So the search runs on a copy with every particle free.
  Scene all_free;
  all_free.cell = scene.cell;
  all_free.plates = scene.plates;
  all_free.particles = P;
  std::fill(all_free.particles.group.begin(), all_free.particles.group.end(),
            static_cast<int>(Group::Free));
  NeighbourSearch search({0.0});
  std::vector<std::pair<std::int32_t, std::int32_t>> pairs;
  search.build(all_free, pairs);
  for (const auto& [i, j] : pairs) {
    double overlap, r;
    if (j >= 0) {
      const double d = scene.cell.shortest(P.position[j] - P.position[i]).norm();
      overlap = P.radius[i] + P.radius[j] - d;
      r = std::min(P.radius[i], P.radius[j]);
    } else {
      const int k = j == kBottomPlateIndex ? kBottom : kTop;
      const double gap = k == kBottom ? P.position[i].y() - scene.plates[k].position.y()
                                      : scene.plates[k].position.y() - P.position[i].y();
      overlap = P.radius[i] - gap;
      r = P.radius[i];
    }
    if (overlap / r > worst.ratio) worst = {overlap / r, P.id[i], j >= 0 ? P.id[j] : j};
  }
  return worst;
}

void refuse_large_overlaps(const Scene& scene, double max_ratio, const std::string& input,
                           const std::string& key) {
  const LargestOverlap w = largest_overlap(scene);
  if (w.ratio <= max_ratio) return;
  char b[160];
  const std::string other = w.j == kBottomPlateIndex ? "the bottom plate"
                            : w.j == kTopPlateIndex  ? "the top plate"
                                                     : "particle " + std::to_string(w.j);
  std::snprintf(b, sizeof b, "%.3g of the smaller radius", w.ratio);
  throw UserError(input + ": particle " + std::to_string(w.i) + " overlaps " + other + " by " + b +
                  ", above " + key + " = " + std::to_string(max_ratio) +
                  " (the first step would blow the packing apart)");
}

} // namespace gouge
