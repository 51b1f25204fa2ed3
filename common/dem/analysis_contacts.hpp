// Contact selections of the analysis (SI §2.3, §2.4): the particle-particle
// force network with its branch vectors, and the sliding contacts away from
// the plates. Pure functions; no I/O.
#pragma once

#include "core/scene.hpp"

#include <cstddef>
#include <vector>

namespace gouge {

/// The segment between the centres of a contact's particles: from x_i to
/// x_i + shortest(x_j − x_i), so that a pair across a periodic face is not drawn
/// across the cell.
struct Branch {
  Vec3 from;
  Vec3 to;
  Vec3 midpoint() const { return 0.5 * (from + to); }
};

/// Indices into scene.contacts of the touching particle-particle contacts, in order.
std::vector<std::size_t> particle_contacts(const Scene& scene);

/// Branch of a particle-particle contact (c.j >= 0).
Branch contact_branch(const Scene& scene, const Contact& c);

/// Contact midpoint brought into the cell along x and z.
Vec3 contact_midpoint(const Scene& scene, const Contact& c);

/// Distance from height y to the nearer plate face, m (negative outside the layer).
double plate_distance(const Scene& scene, double y);

/// Sliding particle-particle contacts (|F_t| >= F_n tan φ, is_sliding) whose midpoint
/// lies at least `plate_exclusion` (m) from both plate faces, in contact order.
std::vector<std::size_t> sliding_contacts(const Scene& scene, double tan_phi,
                                          double plate_exclusion);

} // namespace gouge
