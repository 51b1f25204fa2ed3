#include "io/series_csv.hpp"

#include "core/errors.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace gouge {

int SeriesTable::find(const std::string& name) const {
  for (std::size_t c = 0; c < names.size(); ++c)
    if (names[c] == name) return int(c);
  return -1;
}

namespace {
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  std::string cell;
  while (std::getline(s, cell, ','))
    out.push_back(cell);
  return out;
}
} // namespace

std::optional<SeriesTable> read_series_csv(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw UserError(path + ": cannot open");
  SeriesTable t;
  t.path = path;
  t.stage = std::filesystem::path(path).stem().string();
  std::string line;
  if (!std::getline(f, line)) return std::nullopt;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  for (const std::string& h : split(line)) {
    const auto open = h.rfind(" [");
    if (open == std::string::npos || h.empty() || h.back() != ']') return std::nullopt;
    t.names.push_back(h.substr(0, open));
    t.units.push_back(h.substr(open + 2, h.size() - open - 3));
  }
  if (t.names.empty()) return std::nullopt;
  t.columns.assign(t.names.size(), {});
  for (int number = 2; std::getline(f, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const auto cells = split(line);
    if (cells.size() != t.names.size())
      throw UserError(path + ": line " + std::to_string(number) + ": " +
                      std::to_string(cells.size()) + " values, the header has " +
                      std::to_string(t.names.size()));
    for (std::size_t c = 0; c < cells.size(); ++c) {
      char* end = nullptr;
      const double v = std::strtod(cells[c].c_str(), &end);
      if (end == cells[c].c_str())
        throw UserError(path + ": line " + std::to_string(number) + ": column " + t.names[c] +
                        ": not a number");
      t.columns[c].push_back(v);
    }
  }
  return t;
}

} // namespace gouge
