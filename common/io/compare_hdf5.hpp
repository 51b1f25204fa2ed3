// Comparison of two HDF5 files object by object (gouge-compare): every group,
// dataset and attribute found by walking both files, not only the ones Scene
// knows. Numbers agree when |a − b| <= atol + rtol·|b| element by element (NaN
// equals NaN); strings and other types agree when equal.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace gouge {

struct CompareTolerance {
  double rtol = 0; ///< relative to |b|
  double atol = 0; ///< absolute, in the dataset's unit
};

/// The outcome for one dataset ("/particles/position") or attribute
/// ("/particles/radius@unit", "/@code_version" for the root's).
struct ObjectComparison {
  std::string name;
  bool is_attribute = false;
  bool numeric = false;     ///< max_abs / max_rel are meaningful
  std::size_t elements = 0; ///< compared elements (0 when the shapes differ)
  double max_abs = 0;       ///< largest |a − b|
  double max_rel = 0;       ///< largest |a − b| / |b| (inf when b = 0 and a ≠ 0)
  bool agree = true;
  std::string problem; ///< why they disagree when it is not a value difference
};

/// What gouge-compare leaves out unless --strict: wall-clock figures, which differ between
/// two runs of the same bits (the time series' solve times).
inline const std::vector<std::string> kDefaultCompareIgnore = {"/time_series/wall_clock"};

/// True when `name` (an object's full name) is ignored by one of `ignore`: equal to the
/// full name, to the attribute's name after '@', or to a group the object is in (by its
/// full name, "/time_series", or by its own name, "time_series").
bool is_ignored(const std::string& name, const std::vector<std::string>& ignore);

/// Compares the files. Throws UserError "<path>: ..." when a file cannot be read.
std::vector<ObjectComparison> compare_hdf5_files(const std::string& a, const std::string& b,
                                                 const CompareTolerance& tolerance,
                                                 const std::vector<std::string>& ignore);

} // namespace gouge
