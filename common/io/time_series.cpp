#include "io/time_series.hpp"

#include "core/errors.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <stdexcept>
#include <unistd.h>

namespace gouge {

namespace {

constexpr const char* kGroup = "time_series";
constexpr const char* kRows = "rows";
/// The wall-clock columns, kept apart from the simulated ones: they differ between two
/// runs of the same bits, and gouge-compare leaves /time_series/wall_clock out by default.
constexpr const char* kWallClock = "wall_clock";
/// The CSV header line as bytes (one per int64), to check the columns' names on restore.
constexpr const char* kHeader = "header";

std::string header_line(const std::vector<Column>& columns) {
  std::string line;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (c) line += ',';
    line += columns[c].name + " [" + columns[c].unit + "]";
  }
  return line;
}

} // namespace

TimeSeries::TimeSeries(std::vector<Column> columns) : columns_(std::move(columns)) {
  if (columns_.empty()) throw std::invalid_argument("TimeSeries: no columns");
  for (const Column& c : columns_)
    if (c.name.find_first_of(",\n\r") != std::string::npos ||
        c.unit.find_first_of(",\n\r") != std::string::npos)
      throw std::invalid_argument("TimeSeries: column '" + c.name +
                                  "' has a comma or a line break in its name or unit");
}

void TimeSeries::add_row(const std::vector<double>& values) {
  if (values.size() != columns_.size())
    throw std::invalid_argument("TimeSeries::add_row: " + std::to_string(values.size()) +
                                " values for " + std::to_string(columns_.size()) + " columns");
  data_.insert(data_.end(), values.begin(), values.end());
}

std::size_t TimeSeries::rows() const {
  return data_.size() / columns_.size();
}

double TimeSeries::at(std::size_t r, const std::string& name) const {
  if (r >= rows())
    throw std::out_of_range("TimeSeries::at: row " + std::to_string(r) + " of " +
                            std::to_string(rows()));
  for (std::size_t c = 0; c < columns_.size(); ++c)
    if (columns_[c].name == name) return data_[r * columns_.size() + c];
  throw std::out_of_range("TimeSeries::at: no column '" + name + "'");
}

void TimeSeries::write_csv(const std::string& path) const {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  auto fail = [&](const std::string& why) {
    std::remove(tmp.c_str());
    throw UserError(path + ": cannot write: " + why);
  };
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (!f) {
    const std::string why = std::strerror(errno);
    throw UserError(path + ": cannot write: " + why + " (creating " + tmp + ")");
  }
  bool ok = std::fprintf(f, "%s\n", header_line(columns_).c_str()) >= 0;
  const std::size_t nc = columns_.size();
  for (std::size_t r = 0; ok && r < rows(); ++r) {
    for (std::size_t c = 0; ok && c < nc; ++c)
      ok = std::fprintf(f, c + 1 < nc ? "%.17g," : "%.17g\n", data_[r * nc + c]) >= 0;
  }
  ok = ok && std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
  int err = ok ? 0 : errno;
  if (std::fclose(f) != 0 && ok) {
    ok = false;
    err = errno;
  }
  if (!ok) fail(std::strerror(err ? err : EIO));
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail(std::strerror(errno));
}

void TimeSeries::save(Scene& scene) const {
  StateGroup& g = scene.state[kGroup];
  const std::size_t nc = columns_.size();
  StateArray rows, wall;
  rows.columns = wall.columns = 0;
  for (const Column& c : columns_)
    (c.wall_clock ? wall : rows).columns += 1;
  for (std::size_t k = 0; k < data_.size(); ++k)
    (columns_[k % nc].wall_clock ? wall : rows).real.push_back(data_[k]);
  g[kRows] = std::move(rows);
  if (wall.columns > 0)
    g[kWallClock] = std::move(wall);
  else
    g.erase(kWallClock);
  StateArray header;
  for (unsigned char ch : header_line(columns_))
    header.integer.push_back(ch);
  g[kHeader] = std::move(header);
}

void TimeSeries::restore(const Scene& scene) {
  const auto g = scene.state.find(kGroup);
  if (g == scene.state.end() || !g->second.count(kRows))
    throw UserError("time series: the checkpoint has no saved rows (/time_series/rows)");
  const StateArray& rows = g->second.at(kRows);
  std::size_t wall_columns = 0;
  for (const Column& c : columns_)
    wall_columns += c.wall_clock ? 1 : 0;
  const std::size_t sim_columns = columns_.size() - wall_columns;
  if (rows.columns != sim_columns)
    throw UserError("time series: the checkpoint has " + std::to_string(rows.columns) +
                    " columns, this stage writes " + std::to_string(sim_columns));
  if (!rows.integer.empty() || rows.real.size() % rows.columns != 0)
    throw UserError("time series: /time_series/rows is not a table of " +
                    std::to_string(rows.columns) + " columns");
  const std::size_t n = rows.real.size() / rows.columns;
  const auto w = g->second.find(kWallClock);
  const bool has_wall = wall_columns > 0 && w != g->second.end();
  if (has_wall && (w->second.columns != wall_columns || w->second.real.size() != n * wall_columns))
    throw UserError("time series: /time_series/wall_clock is not a table of " + std::to_string(n) +
                    " rows and " + std::to_string(wall_columns) + " columns");
  const auto h = g->second.find(kHeader);
  if (h != g->second.end()) {
    std::string saved;
    for (std::int64_t ch : h->second.integer)
      saved.push_back(static_cast<char>(ch));
    if (saved != header_line(columns_))
      throw UserError("time series: the checkpoint's columns are '" + saved + "', expected '" +
                      header_line(columns_) + "'");
  }
  data_.assign(n * columns_.size(), 0.0); // wall-clock figures not saved: 0
  for (std::size_t r = 0; r < n; ++r) {
    std::size_t a = 0, b = 0;
    for (std::size_t c = 0; c < columns_.size(); ++c)
      data_[r * columns_.size() + c] =
          columns_[c].wall_clock ? (has_wall ? w->second.real[r * wall_columns + b++] : 0.0)
                                 : rows.real[r * sim_columns + a++];
  }
}

} // namespace gouge
