// The time-series figure of one stage CSV: stacked panels (friction, pore
// pressure, slip velocity, porosity, stresses, thickness, ... as the stage has
// them) against shear strain when the stage has it, else time.
#pragma once

#include "io/series_csv.hpp"

#include <string>
#include <vector>

namespace gouge::post {

/// A time to mark with a vertical line (a snapshot of this stage).
struct Marker {
  double time = 0; ///< s
  std::string label;
};

/// Returns the number of panels drawn (0: nothing to plot, no file written).
int write_series_figure(const std::string& path, const SeriesTable& table,
                        const std::vector<Marker>& markers);

} // namespace gouge::post
