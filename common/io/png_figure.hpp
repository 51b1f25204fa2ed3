// PNG output of a figure canvas through VTK's vtkPNGWriter (no display needed).
#pragma once

#include "io/figure_canvas.hpp"

#include <string>

namespace gouge::figure {

/// Writes the canvas atomically (temporary file + rename); throws UserError on failure.
void write_png(const std::string& path, const Canvas& canvas);

} // namespace gouge::figure
