// VTK (.vtp) writer of particles: one vertex per sphere centre with the point
// data radius (m), velocity (m/s), displacement (m, given by the caller),
// rotation (rad, the accumulated rotation vector of the checkpoint),
// rotation_magnitude, rotation_z, group (0 free, 1 bottom, 2 top) and id.
// The field data TimeValue carries the checkpoint time (s).
#pragma once

#include "core/scene.hpp"

#include <cstddef>
#include <span>
#include <string>

namespace gouge {

/// Writes the particles `subset` (indices into scene.particles); `displacement` has one
/// entry per particle of the scene. Atomic; throws UserError when it cannot write.
void write_particles_vtp(const std::string& path, const Scene& scene,
                         std::span<const std::size_t> subset, std::span<const Vec3> displacement);

} // namespace gouge
