// Figures of the vertical slice seen along z (x right, y up, the nearer
// particles on top), in the manner of the paper's figures: particle rotations
// about z, the contact force network, and the sliding contacts.
#pragma once

#include "core/scene.hpp"
#include "dem/analysis_forces.hpp"
#include "dem/analysis_slice.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace gouge::post {

struct SliceView {
  const Scene* scene = nullptr;
  std::string title;
  Slice slice;
  std::vector<std::size_t> particles; ///< in the slice
};

/// Particles coloured by rotation z on a diverging scale ±limit (rad); glued ones grey.
void write_rotation_figure(const std::string& path, const SliceView& view, double limit);

/// Contacts (indices into scene.contacts) drawn as branches, width and colour by the
/// normal force normalised over `range`.
void write_force_figure(const std::string& path, const SliceView& view,
                        const std::vector<std::size_t>& contacts, const ForceRange& range);

/// Sliding contacts as dots at their midpoints; the plate bands left out are shaded.
void write_sliding_figure(const std::string& path, const SliceView& view,
                          const std::vector<std::size_t>& sliding, double plate_exclusion);

} // namespace gouge::post
