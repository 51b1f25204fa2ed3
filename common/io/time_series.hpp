// The time series a stage writes beside its checkpoint as <out>.csv. Rows are
// kept in memory and stored in the Scene state (group "time_series"), so a
// resumed run writes the same CSV as an uninterrupted one.
#pragma once

#include "core/scene.hpp"

#include <string>
#include <vector>

namespace gouge {

struct Column {
  std::string name; ///< e.g. "shear_stress"
  std::string unit; ///< e.g. "Pa"; "1" for dimensionless
  /// A wall-clock figure (a solve time): in the CSV like any other column, but saved in the
  /// checkpoint apart, as /time_series/wall_clock, so that two runs of the same bits agree.
  bool wall_clock = false;
};

class TimeSeries {
public:
  explicit TimeSeries(std::vector<Column> columns);
  void add_row(const std::vector<double>& values); ///< one value per column
  std::size_t rows() const;
  const std::vector<Column>& columns() const { return columns_; }
  /// Value of column `name` in row r.
  double at(std::size_t r, const std::string& name) const;
  const std::vector<double>& data() const { return data_; }

  /// Header "name [unit],..." then rows with 17 significant digits; atomic write.
  void write_csv(const std::string& path) const;
  /// Stores the rows in scene.state["time_series"] / restores them (same columns).
  void save(Scene& scene) const;
  void restore(const Scene& scene);

private:
  std::vector<Column> columns_;
  std::vector<double> data_;
};

} // namespace gouge
