#include "series_figure.hpp"

#include "io/figure_axes.hpp"
#include "io/png_figure.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>

namespace gouge::post {

using namespace figure;

namespace {

struct Panel {
  const char* title;
  std::vector<const char*> columns; ///< the first present group is used
};

/// Display unit of a column: a factor and the unit text.
struct Display {
  double factor = 1;
  std::string unit;
};

Display display_unit(const std::string& unit, double max_abs) {
  if (unit == "Pa") return max_abs >= 1e5 ? Display{1e-6, "MPa"} : Display{1e-3, "kPa"};
  if (unit == "m") return {1e3, "mm"};
  if (unit == "s") return max_abs < 0.1 ? Display{1e3, "ms"} : Display{1, "s"};
  if (unit == "1") return {1, ""};
  return {1, unit};
}

const std::array<Color, 4> kLineColors{Color{0.0, 0.27, 0.6, 1}, Color{0.85, 0.33, 0.1, 1},
                                       Color{0.2, 0.6, 0.2, 1}, Color{0.5, 0.2, 0.6, 1}};

} // namespace

int write_series_figure(const std::string& path, const SeriesTable& t,
                        const std::vector<Marker>& markers) {
  // Groups of alternatives per panel: a panel shows the first alternative present.
  const std::vector<std::vector<std::vector<std::string>>> panels{
      {{"friction"}},
      {{"imposed_pressure", "mean_pore_pressure", "max_pore_pressure"}},
      {{"slip_velocity"}, {"top_plate_velocity_x"}},
      {{"porosity_gap", "porosity_band"}},
      {{"normal_stress", "effective_normal_stress", "shear_stress"}},
      {{"thickness"}, {"gap"}},
      {{"coordination"}},
      {{"sliding_contacts"}},
      {{"kinetic_energy"}},
      {{"unbalanced_force"}}};
  constexpr std::size_t kMaxPanels = 6;
  std::vector<std::vector<int>> chosen;
  for (const auto& alternatives : panels) {
    for (const auto& group : alternatives) {
      std::vector<int> cols;
      for (const auto& name : group)
        if (int c = t.find(name); c >= 0) cols.push_back(c);
      if (!cols.empty()) {
        chosen.push_back(cols);
        break;
      }
    }
    if (chosen.size() == kMaxPanels) break;
  }
  if (chosen.empty() || t.rows() < 2) return 0;

  int xcol = t.find("shear_strain");
  const bool strain = xcol >= 0;
  if (!strain) xcol = t.find("time");
  if (xcol < 0) return 0;
  const auto& xs = t.columns[std::size_t(xcol)];
  double xmax_abs = 0;
  for (double v : xs)
    xmax_abs = std::max(xmax_abs, std::abs(v));
  const Display xd = strain ? Display{1, ""} : display_unit("s", xmax_abs);
  const double xlo = xs.front() * xd.factor, xhi = xs.back() * xd.factor;

  const int width = 1100, panel_h = 240, gap = 26, left = 150, right = 40, top = 60, bottom = 80;
  const int height = top + int(chosen.size()) * (panel_h + gap) - gap + bottom;
  Canvas canvas(width, height);
  // The file's name, not its path: a figure should not carry the machine's folders.
  const std::string name = std::filesystem::path(t.path).filename().string();
  canvas.text(width / 2.0, 18, t.stage + " time series (" + name + ")", kBlack, 2, Align::Center);

  for (std::size_t p = 0; p < chosen.size(); ++p) {
    const auto& cols = chosen[p];
    double lo = INFINITY, hi = -INFINITY, max_abs = 0;
    for (int c : cols)
      for (double v : t.columns[std::size_t(c)])
        if (std::isfinite(v)) {
          lo = std::min(lo, v);
          hi = std::max(hi, v);
          max_abs = std::max(max_abs, std::abs(v));
        }
    if (!std::isfinite(lo)) lo = hi = 0;
    const Display yd = display_unit(t.units[std::size_t(cols[0])], max_abs);
    const Range yr = nice_range(lo * yd.factor, hi * yd.factor, 4);
    const double y0 = top + double(p) * (panel_h + gap);
    Axes ax(left, y0, width - right, y0 + panel_h, {xlo, xhi}, yr);
    const bool last = p + 1 == chosen.size();
    std::string ylabel = cols.size() == 1 ? t.names[std::size_t(cols[0])] : "";
    if (cols.size() > 1)
      ylabel = t.names[std::size_t(cols[0])].find("pressure") != std::string::npos   ? "pressure"
               : t.names[std::size_t(cols[0])].find("porosity") != std::string::npos ? "porosity"
                                                                                     : "stress";
    std::replace(ylabel.begin(), ylabel.end(), '_', ' ');
    if (!yd.unit.empty()) ylabel += " [" + yd.unit + "]";
    const std::string xlabel =
        strain ? "shear strain" : ("time" + (xd.unit.empty() ? "" : " [" + xd.unit + "]"));
    ax.draw(canvas, xlabel, ylabel, last);
    ax.clip(canvas);
    for (const Marker& m : markers) {
      if (strain) break;
      const double x = ax.px(m.time * xd.factor);
      for (double y = ax.top(); y < ax.bottom(); y += 8)
        canvas.line(x, y, x, std::min(y + 4, ax.bottom()), 1.2, {0.4, 0.4, 0.4, 1});
      if (p == 0) canvas.text(x + 4, ax.top() + 4, m.label, {0.3, 0.3, 0.3, 1}, 1);
    }
    for (std::size_t k = 0; k < cols.size(); ++k) {
      const auto& ys = t.columns[std::size_t(cols[k])];
      const Color col = kLineColors[k % kLineColors.size()];
      for (std::size_t r = 1; r < ys.size(); ++r) {
        if (!std::isfinite(ys[r - 1]) || !std::isfinite(ys[r])) continue;
        canvas.line(ax.px(xs[r - 1] * xd.factor), ax.py(ys[r - 1] * yd.factor),
                    ax.px(xs[r] * xd.factor), ax.py(ys[r] * yd.factor), 2.0, col);
      }
    }
    canvas.reset_clip();
    if (cols.size() > 1) {
      double ly = ax.top() + 10;
      for (std::size_t k = 0; k < cols.size(); ++k, ly += 22) {
        const Color col = kLineColors[k % kLineColors.size()];
        canvas.fill_rect(ax.left() + 10, ly,
                         ax.left() + 10 + 28 + 8 +
                             Canvas::text_width(t.names[std::size_t(cols[k])], 2) + 6,
                         ly + 20, {1, 1, 1, 0.8});
        canvas.line(ax.left() + 14, ly + 9, ax.left() + 38, ly + 9, 3, col);
        canvas.text(ax.left() + 44, ly + 2, t.names[std::size_t(cols[k])], kBlack, 2);
      }
    }
  }
  write_png(path, canvas);
  return int(chosen.size());
}

} // namespace gouge::post
