// A loose random sample for gouge-generate: `count` spheres with diameters uniform
// in [d_min, d_max], placed without overlap (periodic images included) by random
// sequential addition in a periodic box between two plates, largest first.
#pragma once

#include "config/scene_config.hpp"
#include "core/scene.hpp"

#include <functional>
#include <string>

namespace gouge {

/// Deterministic for a given seed. Particles are ordered spatially (for cache locality)
/// and numbered 0..N-1 in that order. Throws UserError if the box cannot hold them.
/// `interrupted` is polled as the spheres are placed (throws Interrupted when it returns true).
/// Refuses (UserError naming [sample] count) a sample that would not fit in the memory
/// available, before allocating it.
Scene generate_loose_packing(const SampleParams& params, const std::string& config_file,
                             const std::function<bool()>& interrupted = {});

/// The memory test of generate_loose_packing alone.
void check_generation_memory(const SampleParams& params, const std::string& config_file);

} // namespace gouge
