// Normalisation of contact normal forces over several stages (SI §2.3): the min
// and max over all the stages compared, so that one colour means one force in
// every figure. Pure functions; no I/O.
#pragma once

#include "core/scene.hpp"

#include <limits>

namespace gouge {

struct ForceRange {
  double min = std::numeric_limits<double>::infinity();  ///< N
  double max = -std::numeric_limits<double>::infinity(); ///< N

  bool empty() const { return !(min <= max); }
  /// Widens the range by the touching particle-particle contacts of the scene.
  void include(const Scene& scene);
  /// (F − min) / (max − min), in [0, 1] for a force of an included scene; 0 when the
  /// range is a single value or empty.
  double normalise(double force) const;
};

} // namespace gouge
