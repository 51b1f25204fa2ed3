// Reading the time series a stage writes beside its checkpoint (<out>.csv,
// header "name [unit],...", then rows of numbers).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace gouge {

struct SeriesTable {
  std::string path;
  std::string stage; ///< the file's stem: "compact", "shear", "inject", ...
  std::vector<std::string> names;
  std::vector<std::string> units;
  std::vector<std::vector<double>> columns; ///< columns[c][row]

  /// Index of a column, or -1.
  int find(const std::string& name) const;
  std::size_t rows() const { return columns.empty() ? 0 : columns[0].size(); }
};

/// Reads a stage CSV. Returns nothing when the header is not "name [unit]" columns (not
/// a stage time series); throws UserError "<path>: line N: ..." for a malformed row.
std::optional<SeriesTable> read_series_csv(const std::string& path);

} // namespace gouge
