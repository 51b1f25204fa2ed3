#include "io/figure_canvas.hpp"

#include "io/figure_font.hpp"

#include <algorithm>
#include <cmath>

namespace gouge::figure {

namespace {
std::uint8_t to_byte(double v) {
  return std::uint8_t(std::lround(std::clamp(v, 0.0, 1.0) * 255));
}
} // namespace

Canvas::Canvas(int width, int height, Color bg)
    : width_(std::max(width, 1)), height_(std::max(height, 1)) {
  reset_clip();
  rgb_.resize(std::size_t(width_) * std::size_t(height_) * 3);
  for (std::size_t k = 0; k < rgb_.size(); k += 3) {
    rgb_[k] = to_byte(bg.r);
    rgb_[k + 1] = to_byte(bg.g);
    rgb_[k + 2] = to_byte(bg.b);
  }
}

void Canvas::set_clip(int x0, int y0, int x1, int y1) {
  cx0_ = std::clamp(x0, 0, width_);
  cy0_ = std::clamp(y0, 0, height_);
  cx1_ = std::clamp(x1, 0, width_);
  cy1_ = std::clamp(y1, 0, height_);
}

void Canvas::reset_clip() {
  cx0_ = cy0_ = 0;
  cx1_ = width_;
  cy1_ = height_;
}

void Canvas::blend(int x, int y, Color c, double coverage) {
  if (x < cx0_ || x >= cx1_ || y < cy0_ || y >= cy1_) return;
  const double a = std::clamp(coverage, 0.0, 1.0) * c.a;
  if (a <= 0) return;
  std::uint8_t* p = &rgb_[(std::size_t(y) * std::size_t(width_) + std::size_t(x)) * 3];
  p[0] = to_byte(p[0] / 255.0 * (1 - a) + c.r * a);
  p[1] = to_byte(p[1] / 255.0 * (1 - a) + c.g * a);
  p[2] = to_byte(p[2] / 255.0 * (1 - a) + c.b * a);
}

Color Canvas::pixel(int x, int y) const {
  const std::uint8_t* p = &rgb_[(std::size_t(y) * std::size_t(width_) + std::size_t(x)) * 3];
  return {p[0] / 255.0, p[1] / 255.0, p[2] / 255.0, 1};
}

void Canvas::fill_rect(double x0, double y0, double x1, double y1, Color c) {
  const int a = int(std::floor(std::min(x0, x1))), b = int(std::ceil(std::max(x0, x1)));
  const int d = int(std::floor(std::min(y0, y1))), e = int(std::ceil(std::max(y0, y1)));
  for (int y = std::max(d, cy0_); y < std::min(e, cy1_); ++y)
    for (int x = std::max(a, cx0_); x < std::min(b, cx1_); ++x)
      blend(x, y, c, 1);
}

// Coverage of a pixel by a shape = clamp(half width + 0.5 − distance to its centre):
// a one-pixel ramp at the edge, cheap anti-aliasing.
void Canvas::line(double x0, double y0, double x1, double y1, double width, Color c) {
  const double h = 0.5 * std::max(width, 0.5);
  const int xa = std::max(int(std::floor(std::min(x0, x1) - h - 1)), cx0_);
  const int xb = std::min(int(std::ceil(std::max(x0, x1) + h + 1)), cx1_ - 1);
  const int ya = std::max(int(std::floor(std::min(y0, y1) - h - 1)), cy0_);
  const int yb = std::min(int(std::ceil(std::max(y0, y1) + h + 1)), cy1_ - 1);
  const double dx = x1 - x0, dy = y1 - y0, len2 = dx * dx + dy * dy;
  for (int y = ya; y <= yb; ++y)
    for (int x = xa; x <= xb; ++x) {
      const double px = x + 0.5 - x0, py = y + 0.5 - y0;
      const double t = len2 > 0 ? std::clamp((px * dx + py * dy) / len2, 0.0, 1.0) : 0.0;
      const double d = std::hypot(px - t * dx, py - t * dy);
      const double cover = h + 0.5 - d;
      if (cover > 0) blend(x, y, c, std::min(cover, 1.0) * std::min(1.0, 2 * h));
    }
}

void Canvas::fill_circle(double cx, double cy, double r, Color c) {
  const int xa = std::max(int(std::floor(cx - r - 1)), cx0_);
  const int xb = std::min(int(std::ceil(cx + r + 1)), cx1_ - 1);
  const int ya = std::max(int(std::floor(cy - r - 1)), cy0_);
  const int yb = std::min(int(std::ceil(cy + r + 1)), cy1_ - 1);
  for (int y = ya; y <= yb; ++y)
    for (int x = xa; x <= xb; ++x) {
      const double cover = r + 0.5 - std::hypot(x + 0.5 - cx, y + 0.5 - cy);
      if (cover > 0) blend(x, y, c, std::min(cover, 1.0));
    }
}

void Canvas::circle(double cx, double cy, double r, double width, Color c) {
  const double h = 0.5 * width;
  const int xa = std::max(int(std::floor(cx - r - h - 1)), cx0_);
  const int xb = std::min(int(std::ceil(cx + r + h + 1)), cx1_ - 1);
  const int ya = std::max(int(std::floor(cy - r - h - 1)), cy0_);
  const int yb = std::min(int(std::ceil(cy + r + h + 1)), cy1_ - 1);
  for (int y = ya; y <= yb; ++y)
    for (int x = xa; x <= xb; ++x) {
      const double d = std::abs(std::hypot(x + 0.5 - cx, y + 0.5 - cy) - r);
      const double cover = h + 0.5 - d;
      if (cover > 0) blend(x, y, c, std::min(cover, 1.0));
    }
}

int Canvas::text_width(const std::string& s, int scale) {
  return s.empty() ? 0 : (int(s.size()) * kGlyphAdvance - 1) * scale;
}

void Canvas::text(double x, double y, const std::string& s, Color c, int scale, Align align) {
  double left = x;
  if (align == Align::Center) left -= 0.5 * text_width(s, scale);
  if (align == Align::Right) left -= text_width(s, scale);
  const int x0 = int(std::lround(left)), y0 = int(std::lround(y));
  for (std::size_t k = 0; k < s.size(); ++k) {
    const auto& g = glyph(s[k]);
    const int gx = x0 + int(k) * kGlyphAdvance * scale;
    for (int row = 0; row < kGlyphHeight; ++row)
      for (int col = 0; col < kGlyphWidth; ++col)
        if (g[std::size_t(row)] & (0x10 >> col))
          for (int sy = 0; sy < scale; ++sy)
            for (int sx = 0; sx < scale; ++sx)
              blend(gx + col * scale + sx, y0 + row * scale + sy, c, 1);
  }
}

void Canvas::text_vertical(double x, double y_center, const std::string& s, Color c, int scale) {
  // Rotated 90° counter-clockwise: the glyph's columns run up, its rows run right.
  const int x0 = int(std::lround(x));
  const int y0 = int(std::lround(y_center + 0.5 * text_width(s, scale)));
  for (std::size_t k = 0; k < s.size(); ++k) {
    const auto& g = glyph(s[k]);
    const int gy = y0 - int(k) * kGlyphAdvance * scale;
    for (int row = 0; row < kGlyphHeight; ++row)
      for (int col = 0; col < kGlyphWidth; ++col)
        if (g[std::size_t(row)] & (0x10 >> col))
          for (int sy = 0; sy < scale; ++sy)
            for (int sx = 0; sx < scale; ++sx)
              blend(x0 + row * scale + sx, gy - col * scale - sy - 1, c, 1);
  }
}

} // namespace gouge::figure
