// Plot axes for the figures: a data-to-pixel mapping over a pixel rectangle,
// a frame with "nice" ticks (1, 2, 5 × 10^k) and tick labels, axis titles, and
// a vertical colour bar.
#pragma once

#include "io/figure_canvas.hpp"

#include <functional>
#include <string>
#include <vector>

namespace gouge::figure {

struct Range {
  double lo = 0, hi = 1;
};

/// Tick values covering [lo, hi] with about `target` intervals, multiples of a nice step.
std::vector<double> nice_ticks(double lo, double hi, int target);
/// The data range widened to whole nice steps (a flat range gets a small width).
Range nice_range(double lo, double hi, int target = 5);
/// A tick label: the shortest of %g forms that tells ticks `step` apart; 0 for round-off.
std::string tick_label(double v, double step);

class Axes {
public:
  /// Pixel rectangle [x0, x1] × [y0, y1] (y0 top) showing x range × y range (y up).
  Axes(double x0, double y0, double x1, double y1, Range x, Range y);
  double px(double x) const { return x0_ + (x - xr_.lo) / (xr_.hi - xr_.lo) * (x1_ - x0_); }
  double py(double y) const { return y1_ - (y - yr_.lo) / (yr_.hi - yr_.lo) * (y1_ - y0_); }
  /// Pixels per data unit along x.
  double x_scale() const { return (x1_ - x0_) / (xr_.hi - xr_.lo); }
  void clip(Canvas& c) const;
  /// Frame, ticks and labels; an empty label draws no title; tick labels on the x
  /// axis only when x_labels.
  void draw(Canvas& c, const std::string& xlabel, const std::string& ylabel,
            bool x_labels = true) const;
  double left() const { return x0_; }
  double right() const { return x1_; }
  double top() const { return y0_; }
  double bottom() const { return y1_; }

private:
  double x0_, y0_, x1_, y1_;
  Range xr_, yr_;
};

/// A vertical colour bar in the pixel rectangle with ticks on its right and a title above.
void draw_colorbar(Canvas& c, double x0, double y0, double x1, double y1, Range range,
                   const std::function<Color(double)>& color_of, const std::string& title);

} // namespace gouge::figure
