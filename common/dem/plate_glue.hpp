// Rough plates: the particles touching a plate when shear starts are glued to it and
// move rigidly with it from then on (docs/design.md §1).
#pragma once

#include "core/scene.hpp"

#include <array>

namespace gouge {

/// Glues to each plate the free particles within `distance` (m) of its face (those
/// touching it when distance = 0), and drops the contacts that gluing makes internal to
/// a plate. Returns how many were glued to the bottom and to the top plate.
std::array<std::int64_t, 2> glue_to_plates(Scene& scene, double distance);

} // namespace gouge
