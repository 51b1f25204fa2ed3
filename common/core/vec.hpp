// Vector and quaternion types used everywhere (Eigen, double precision, SI units).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace gouge {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;

/// Axes of the scene: x = shear direction (periodic), y = vertical (plates), z = out of plane.
inline constexpr int kShearAxis = 0;
inline constexpr int kVerticalAxis = 1;
inline constexpr int kNormalAxis = 2;

} // namespace gouge
