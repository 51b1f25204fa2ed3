#include "io/figure_colormap.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace gouge::figure {

namespace {
template <std::size_t N>
Color interpolate(const std::array<Color, N>& stops, double t) {
  t = std::clamp(t, 0.0, 1.0) * double(N - 1);
  const std::size_t k = std::min(std::size_t(t), N - 2);
  const double f = t - double(k);
  const Color& a = stops[k];
  const Color& b = stops[k + 1];
  return {a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b), 1};
}
} // namespace

Color diverging(double t) {
  static const std::array<Color, 5> stops{Color{0.02, 0.19, 0.38}, Color{0.40, 0.66, 0.81},
                                          Color{0.97, 0.97, 0.97}, Color{0.94, 0.54, 0.38},
                                          Color{0.40, 0.0, 0.12}};
  return interpolate(stops, 0.5 * (std::clamp(t, -1.0, 1.0) + 1));
}

Color sequential(double t) {
  static const std::array<Color, 5> stops{Color{0.99, 0.93, 0.63}, Color{0.99, 0.62, 0.26},
                                          Color{0.89, 0.26, 0.18}, Color{0.55, 0.05, 0.20},
                                          Color{0.10, 0.02, 0.05}};
  return interpolate(stops, t);
}

} // namespace gouge::figure
