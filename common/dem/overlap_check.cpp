#include "dem/overlap_check.hpp"

#include "core/errors.hpp"
#include "dem/neighbour_search.hpp"

#include <algorithm>
#include <cmath>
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

double solid_fraction(const Scene& scene) {
  double solid = 0;
  for (double r : scene.particles.radius)
    solid += 4.0 / 3.0 * M_PI * r * r * r;
  return solid / (scene.gap() * scene.cell.area());
}

void refuse_implausible_packing(const Scene& scene, double max_ratio, const std::string& input,
                                const std::string& key) {
  // A generated sample starts at [sample] initial_solid_fraction >= 0.01 and compaction
  // makes it denser; spheres cannot fill more than the space (0.74 at the densest). A cell
  // or gap far off these (a hand-edited /cell/size x 1e6) would have the neighbour search
  // bin an empty box for minutes.
  const double f = solid_fraction(scene);
  if (!(f >= kMinSolidFraction && f <= 1)) {
    char b[200];
    std::snprintf(b, sizeof b,
                  "the spheres fill %.3g of the space between the plates (/cell/size, "
                  "/plates/position), outside %.3g .. 1: not a packing",
                  f, kMinSolidFraction);
    throw UserError(input + ": " + b);
  }
  refuse_large_overlaps(scene, max_ratio, input, key);
}

} // namespace gouge
