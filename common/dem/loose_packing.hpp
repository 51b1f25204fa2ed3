// A loose random sample for gouge-generate: `count` spheres with diameters uniform
// in [d_min, d_max], placed without overlap (periodic images included) by random
// sequential addition in a periodic box between two plates, largest first.
#pragma once

#include "config/scene_config.hpp"
#include "core/scene.hpp"

namespace gouge {

/// Deterministic for a given seed. Particles are ordered spatially (for cache locality)
/// and numbered 0..N-1 in that order. Throws UserError if the box cannot hold them.
Scene generate_loose_packing(const SampleParams& params, const std::string& config_file);

} // namespace gouge
