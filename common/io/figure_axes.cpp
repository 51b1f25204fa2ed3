#include "io/figure_axes.hpp"

#include "io/figure_font.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace gouge::figure {

namespace {
double nice_step(double span, int target) {
  const double raw = span / std::max(target, 1);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  const double m = raw / p;
  return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}
Range widen_flat(double lo, double hi) {
  if (!(hi > lo)) {
    const double w = lo != 0 ? 0.05 * std::abs(lo) : 1.0;
    return {lo - w, hi + w};
  }
  return {lo, hi};
}
} // namespace

std::vector<double> nice_ticks(double lo, double hi, int target) {
  const Range r = widen_flat(lo, hi);
  const double step = nice_step(r.hi - r.lo, target);
  std::vector<double> t;
  for (double k = std::ceil(r.lo / step - 1e-9); k * step <= r.hi + 1e-9 * step; k += 1)
    t.push_back(k * step);
  return t;
}

Range nice_range(double lo, double hi, int target) {
  const Range r = widen_flat(lo, hi);
  const double step = nice_step(r.hi - r.lo, target);
  return {std::floor(r.lo / step + 1e-9) * step, std::ceil(r.hi / step - 1e-9) * step};
}

std::string tick_label(double v, double step) {
  if (std::abs(v) < 1e-9 * std::abs(step)) v = 0;
  char b[32];
  step = std::abs(step);
  if (std::abs(v) < 1e6 && step >= 1e-4) { // fixed notation with the step's decimals
    const int decimals = std::max(0, int(std::ceil(-std::log10(step) - 1e-9)));
    std::snprintf(b, sizeof b, "%.*f", decimals, v);
    return b;
  }
  for (int digits = 1; digits < 16; ++digits) {
    std::snprintf(b, sizeof b, "%.*g", digits, v);
    double back = 0;
    std::sscanf(b, "%lf", &back);
    if (std::abs(back - v) < 1e-3 * std::abs(step)) break;
  }
  return b;
}

Axes::Axes(double x0, double y0, double x1, double y1, Range x, Range y)
    : x0_(x0), y0_(y0), x1_(x1), y1_(y1), xr_(widen_flat(x.lo, x.hi)), yr_(widen_flat(y.lo, y.hi)) {
}

void Axes::clip(Canvas& c) const {
  c.set_clip(int(std::floor(x0_)), int(std::floor(y0_)), int(std::ceil(x1_)) + 1,
             int(std::ceil(y1_)) + 1);
}

void Axes::draw(Canvas& c, const std::string& xlabel, const std::string& ylabel,
                bool x_labels) const {
  c.reset_clip();
  const Color frame{0.15, 0.15, 0.15, 1};
  const int s = 2;
  auto xt = nice_ticks(xr_.lo, xr_.hi, std::max(2, int((x1_ - x0_) / 110)));
  auto yt = nice_ticks(yr_.lo, yr_.hi, std::max(2, int((y1_ - y0_) / 60)));
  const double xs = xt.size() > 1 ? xt[1] - xt[0] : 1, ys = yt.size() > 1 ? yt[1] - yt[0] : 1;
  int widest = 0;
  for (double v : xt) {
    const double x = px(v);
    c.line(x, y1_, x, y1_ + 6, 1.5, frame);
    c.line(x, y0_, x, y1_, 1, {0.85, 0.85, 0.85, 0.6});
    if (x_labels) c.text(x, y1_ + 10, tick_label(v, xs), frame, s, Align::Center);
  }
  for (double v : yt) {
    const double y = py(v);
    c.line(x0_ - 6, y, x0_, y, 1.5, frame);
    c.line(x0_, y, x1_, y, 1, {0.85, 0.85, 0.85, 0.6});
    const std::string l = tick_label(v, ys);
    widest = std::max(widest, Canvas::text_width(l, s));
    c.text(x0_ - 10, y - 0.5 * kGlyphHeight * s + 2, l, frame, s, Align::Right);
  }
  c.line(x0_, y0_, x1_, y0_, 1.5, frame);
  c.line(x0_, y1_, x1_, y1_, 1.5, frame);
  c.line(x0_, y0_, x0_, y1_, 1.5, frame);
  c.line(x1_, y0_, x1_, y1_, 1.5, frame);
  if (!xlabel.empty() && x_labels)
    c.text(0.5 * (x0_ + x1_), y1_ + 10 + kLineHeight * s, xlabel, frame, s, Align::Center);
  if (!ylabel.empty()) {
    const int ls = Canvas::text_width(ylabel, s) <= y1_ - y0_ ? s : 1; // long labels smaller
    c.text_vertical(x0_ - 16 - widest - kLineHeight * ls, 0.5 * (y0_ + y1_), ylabel, frame, ls);
  }
}

void draw_colorbar(Canvas& c, double x0, double y0, double x1, double y1, Range range,
                   const std::function<Color(double)>& color_of, const std::string& title) {
  c.reset_clip();
  for (int y = int(y0); y < int(y1); ++y) {
    const double t = 1 - (y + 0.5 - y0) / (y1 - y0);
    c.fill_rect(x0, y, x1, y + 1, color_of(range.lo + t * (range.hi - range.lo)));
  }
  const Color frame{0.15, 0.15, 0.15, 1};
  c.line(x0, y0, x1, y0, 1, frame);
  c.line(x0, y1, x1, y1, 1, frame);
  c.line(x0, y0, x0, y1, 1, frame);
  c.line(x1, y0, x1, y1, 1, frame);
  const auto ticks = nice_ticks(range.lo, range.hi, 4);
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1;
  for (double v : ticks) {
    if (v < range.lo - 1e-9 * step || v > range.hi + 1e-9 * step) continue;
    const double y = y1 - (v - range.lo) / (range.hi - range.lo) * (y1 - y0);
    c.line(x1, y, x1 + 4, y, 1.5, frame);
    c.text(x1 + 12, y - kGlyphHeight + 2, tick_label(v, step), frame, 2);
  }
  c.text(0.5 * (x0 + x1), y0 - 2 * kLineHeight - 4, title, frame, 2, Align::Center);
}

} // namespace gouge::figure
