// A small software raster for figures (no display, no OpenGL): an RGB image
// with anti-aliased lines and filled circles, rectangles, and bitmap-font text.
// Pixel coordinates: x right, y down, (0, 0) the top-left pixel's corner.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace gouge::figure {

struct Color {
  double r = 0, g = 0, b = 0; ///< in [0, 1]
  double a = 1;               ///< opacity
};
inline constexpr Color kBlack{0, 0, 0, 1};
inline constexpr Color kWhite{1, 1, 1, 1};
inline constexpr Color kGrey{0.6, 0.6, 0.6, 1};

enum class Align { Left, Center, Right };

class Canvas {
public:
  Canvas(int width, int height, Color background = kWhite);
  int width() const { return width_; }
  int height() const { return height_; }
  /// Drawing is limited to [x0, x1) × [y0, y1) until reset_clip().
  void set_clip(int x0, int y0, int x1, int y1);
  void reset_clip();

  void fill_rect(double x0, double y0, double x1, double y1, Color c);
  /// A segment of the given width (px) with round caps.
  void line(double x0, double y0, double x1, double y1, double width, Color c);
  void fill_circle(double cx, double cy, double radius, Color c);
  void circle(double cx, double cy, double radius, double width, Color c);
  /// Text with its top at y; `scale` multiplies the font's pixels.
  void text(double x, double y, const std::string& s, Color c, int scale = 2,
            Align align = Align::Left);
  /// Text read bottom to top (a y-axis label), centred on (x, y_center), its left at x.
  void text_vertical(double x, double y_center, const std::string& s, Color c, int scale = 2);
  static int text_width(const std::string& s, int scale = 2);

  /// Row-major RGB bytes, top row first.
  const std::vector<std::uint8_t>& pixels() const { return rgb_; }
  Color pixel(int x, int y) const;

private:
  void blend(int x, int y, Color c, double coverage);
  int width_, height_;
  int cx0_, cy0_, cx1_, cy1_;
  std::vector<std::uint8_t> rgb_;
};

} // namespace gouge::figure
