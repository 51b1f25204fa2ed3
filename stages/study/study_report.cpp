#include "study_report.hpp"

#include "core/errors.hpp"
#include "io/figure_axes.hpp"
#include "io/png_figure.hpp"
#include "io/vtk_write.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace gouge::study {

namespace {

using namespace figure;

std::string number(double v, const char* fmt = "%.4g") {
  if (!std::isfinite(v)) return "—";
  char b[64];
  std::snprintf(b, sizeof b, fmt, v);
  return b;
}

double value_of(const RunResult& r, const Column& c) {
  auto it = r.observables.find(c.key);
  return it == r.observables.end() ? NAN : c.factor * it->second;
}

/// Writes `text` to `path` through a temporary file and a rename.
void write_text(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    out << text;
    if (!out) throw UserError(path + ": cannot write");
  }
  commit_temporary(tmp, path);
}

void write_figure(const std::string& path, const KnobReport& k) {
  const int width = 900, panel_h = 300, gap = 40, left = 130, right = 40, top = 60, bottom = 70;
  const int height = top + int(k.errors.size()) * (panel_h + gap) - gap + bottom;
  Canvas canvas(width, height);
  canvas.text(width / 2.0, 18, k.knob + ": error against wall time", kBlack, 2, Align::Center);
  double tmax = 0;
  for (const auto& r : k.runs)
    tmax = std::max(tmax, r.wall_seconds);
  const Range xr = nice_range(0, tmax * 1.05, 5);
  for (std::size_t p = 0; p < k.errors.size(); ++p) {
    const Column& e = k.errors[p];
    double hi = 0;
    for (const auto& r : k.runs)
      if (double v = value_of(r, e); std::isfinite(v)) hi = std::max(hi, v);
    const Range yr = nice_range(0, hi > 0 ? hi * 1.15 : 1, 4);
    const double y0 = top + double(p) * (panel_h + gap);
    Axes ax(left, y0, width - right, y0 + panel_h, xr, yr);
    ax.draw(canvas, p + 1 == k.errors.size() ? "wall time [s]" : "", e.title, true);
    const Color dot{0.0, 0.27, 0.6, 1};
    for (const auto& r : k.runs) {
      const double v = value_of(r, e);
      if (!std::isfinite(v)) continue;
      const double x = ax.px(r.wall_seconds), y = ax.py(v);
      canvas.fill_circle(x, y, r.reference ? 7 : 5, r.reference ? Color{0.85, 0.33, 0.1, 1} : dot);
      canvas.text(x + 9, y - 16, r.value + (r.reference ? " (ref)" : ""), kBlack, 1);
    }
  }
  write_png(path, canvas);
}

} // namespace

void write_study(const std::string& dir, const std::string& scene,
                 const std::vector<KnobReport>& knobs) {
  std::ostringstream csv, md;
  csv << "knob,value,reference,wall_seconds,steps,observable,value_shown\n";
  md << "# Accuracy against cost\n\nScene: `" << scene
     << "`. Each error is measured against the reference run (ref) of the same scene; wall "
        "times are of one run on this machine.\n";
  for (const auto& k : knobs) {
    md << "\n## " << k.knob << "\n\n" << k.summary << "\n\n| value | wall [s] | steps |";
    for (const auto& c : k.columns)
      md << " " << c.title << " |";
    md << "\n|---|---|---|";
    for (std::size_t c = 0; c < k.columns.size(); ++c)
      md << "---|";
    md << "\n";
    for (const auto& r : k.runs) {
      md << "| " << r.value << (r.reference ? " (ref)" : "") << " | "
         << number(r.wall_seconds, "%.1f") << " | " << r.steps << " |";
      for (const auto& c : k.columns) {
        md << " " << number(value_of(r, c)) << " |";
        csv << k.knob << "," << r.value << "," << (r.reference ? 1 : 0) << ","
            << number(r.wall_seconds, "%.3f") << "," << r.steps << "," << c.key << ","
            << number(value_of(r, c), "%.6g") << "\n";
      }
      md << "\n";
    }
    md << "\n![" << k.knob << "](" << k.knob << ".png)\n";
    write_figure(dir + "/" + k.knob + ".png", k);
  }
  write_text(dir + "/study.csv", csv.str());
  write_text(dir + "/study.md", md.str());
}

} // namespace gouge::study
