#include "study_report.hpp"

#include "core/errors.hpp"
#include "io/vtk_write.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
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

/// The text of `path`, empty when it does not exist.
std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

/// A study.md's knob sections ("## knob" to the next), in order, with the scene it names.
struct PreviousStudy {
  std::string scene;
  std::vector<std::pair<std::string, std::string>> sections; ///< knob, its text
  std::map<std::string, std::string> csv_rows;               ///< knob, its study.csv lines
};

PreviousStudy read_previous(const std::string& dir) {
  PreviousStudy p;
  const std::string md = read_text(std::filesystem::path(dir) / "study.md");
  const auto scene_at = md.find("Scene: `");
  if (scene_at == std::string::npos) return p;
  const auto scene_end = md.find('`', scene_at + 8);
  if (scene_end == std::string::npos) return p;
  p.scene = md.substr(scene_at + 8, scene_end - scene_at - 8);
  for (auto at = md.find("\n## "); at != std::string::npos;) {
    const auto next = md.find("\n## ", at + 1);
    const std::string section = md.substr(at, next == std::string::npos ? next : next - at);
    const auto name_end = section.find('\n', 4);
    p.sections.emplace_back(section.substr(4, name_end - 4), section);
    at = next;
  }
  std::istringstream csv(read_text(std::filesystem::path(dir) / "study.csv"));
  std::string line;
  std::getline(csv, line); // header
  while (std::getline(csv, line))
    p.csv_rows[line.substr(0, line.find(','))] += line + "\n";
  return p;
}

} // namespace

void write_study(const std::string& dir, const std::string& scene,
                 const std::vector<KnobReport>& knobs) {
  std::map<std::string, std::string> csv_of, md_of; // knob → its rows, its section
  for (const auto& k : knobs) {
    std::ostringstream csv, md;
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
    csv_of[k.knob] = csv.str();
    md_of[k.knob] = md.str();
  }
  // The knobs of an earlier study of the same scene in `dir` that this one did not sweep
  // keep their sections and rows, in their order; the knobs swept now replace theirs.
  std::vector<std::string> order;
  const PreviousStudy previous = read_previous(dir);
  if (previous.scene == scene)
    for (const auto& [knob, text] : previous.sections) {
      order.push_back(knob);
      if (!md_of.contains(knob)) {
        md_of[knob] = text;
        csv_of[knob] = previous.csv_rows.contains(knob) ? previous.csv_rows.at(knob) : "";
      }
    }
  for (const auto& k : knobs)
    if (std::find(order.begin(), order.end(), k.knob) == order.end()) order.push_back(k.knob);
  std::string csv = "knob,value,reference,wall_seconds,steps,observable,value_shown\n";
  std::string md = "# Accuracy against cost\n\nScene: `" + scene +
                   "`. Each error is measured against the reference run (ref) of the same "
                   "scene; wall times are of one run on this machine.\n";
  for (const auto& knob : order) {
    csv += csv_of.at(knob);
    md += md_of.at(knob);
  }
  write_text(dir + "/study.csv", csv);
  write_text(dir + "/study.md", md);
}

} // namespace gouge::study
