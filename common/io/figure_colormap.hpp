// Colour maps of the figures: a diverging blue-white-red map for signed values
// (particle rotation about z) and a sequential light-to-dark map for magnitudes
// (normalised contact forces).
#pragma once

#include "io/figure_canvas.hpp"

namespace gouge::figure {

/// t in [-1, 1]: blue (−1), white (0), red (+1); clamped.
Color diverging(double t);
/// t in [0, 1]: pale yellow (0) through orange and red to near-black (1); clamped.
Color sequential(double t);

} // namespace gouge::figure
