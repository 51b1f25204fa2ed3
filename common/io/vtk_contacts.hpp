// VTK (.vtp) writers of the contact analysis (SI §2.3, §2.4).
// Force network: one line per contact between the two centres (the branch from
// x_i, periodic-shortest), cell data normal_force (N), shear_force (N, |F_t|),
// normal_force_normalised (over the ForceRange given), in_slice (0/1),
// particle_i / particle_j (ids). Sliding contacts: one vertex at each contact's
// midpoint (in the cell), point data normal_force, shear_force, mobilised
// friction |F_t| / (F_n tan φ), in_slice. Field data TimeValue (s) in both.
#pragma once

#include "core/scene.hpp"
#include "dem/analysis_forces.hpp"
#include "dem/analysis_slice.hpp"

#include <cstddef>
#include <span>
#include <string>

namespace gouge {

/// `contacts` are indices into scene.contacts of particle-particle contacts.
void write_force_network_vtp(const std::string& path, const Scene& scene,
                             std::span<const std::size_t> contacts, const ForceRange& range,
                             const Slice& slice);

void write_sliding_contacts_vtp(const std::string& path, const Scene& scene,
                                std::span<const std::size_t> contacts, double tan_phi,
                                const Slice& slice);

} // namespace gouge
