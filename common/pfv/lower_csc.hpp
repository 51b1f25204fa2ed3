// A symmetric matrix by its lower triangle, compressed by column: the pressure
// system as CholeskyFactor and SingleCholesky take it.
#pragma once

#include <vector>

namespace gouge::pfv {

/// Lower triangle (row >= column) of a symmetric matrix, compressed by column,
/// row indices sorted within each column.
struct LowerCsc {
  int n = 0;
  std::vector<int> column_start; ///< size n + 1
  std::vector<int> row;
  std::vector<double> value;
};

} // namespace gouge::pfv
