// Vector and quaternion types used everywhere (Eigen, double precision, SI units).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace gouge {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;

/// Axes of the scene: x = shear direction (periodic), y = vertical (plates), z = out of plane.
inline constexpr int kShearAxis = 0;
inline constexpr int kVerticalAxis = 1;
inline constexpr int kNormalAxis = 2;

/// The vectors as one row-major n × 3 array (x0 y0 z0 x1 ...), the layout of the
/// checkpoints' n × 3 datasets and of the effects' saved state.
inline std::vector<double> flatten(const std::vector<Vec3>& v) {
  std::vector<double> out(3 * v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < 3; ++k)
      out[3 * i + k] = v[i][k];
  return out;
}

} // namespace gouge
