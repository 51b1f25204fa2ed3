#include "dem/plate_glue.hpp"

namespace gouge {

std::array<std::int64_t, 2> glue_to_plates(Scene& scene, double distance) {
  auto& P = scene.particles;
  std::array<std::int64_t, 2> glued{0, 0};
  const double yb = scene.plates[kBottom].position.y(), yt = scene.plates[kTop].position.y();
  for (std::size_t p = 0; p < P.size(); ++p) {
    if (!P.is_free(p)) continue;
    if (P.position[p].y() - P.radius[p] <= yb + distance) {
      P.group[p] = static_cast<int>(Group::BottomPlate);
      ++glued[kBottom];
    } else if (P.position[p].y() + P.radius[p] >= yt - distance) {
      P.group[p] = static_cast<int>(Group::TopPlate);
      ++glued[kTop];
    }
  }
  std::erase_if(scene.contacts, [&](const Contact& c) {
    return (c.j == kBottomPlateIndex && P.group[c.i] == 1) ||
           (c.j == kTopPlateIndex && P.group[c.i] == 2) ||
           (c.j >= 0 && P.group[c.i] != 0 && P.group[c.i] == P.group[c.j]);
  });
  return glued;
}

} // namespace gouge
