#include "study_report.hpp"

#include "core/errors.hpp"
#include "io/vtk_write.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace gouge::study {

namespace {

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
    // The figure is made from study.csv by scripts/figures/study.py (docs/figures.md).
    md << "\n![" << k.knob << "](" << k.knob << ".png)\n";
  }
  write_text(dir + "/study.csv", csv.str());
  write_text(dir + "/study.md", md.str());
}

} // namespace gouge::study
