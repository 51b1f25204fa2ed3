// The leapfrog update of four consecutive free particles at once (AVX2), shared by
// leapfrog.cpp and leapfrog_avx2.cpp. Every lane performs the scalar update's operations
// in its order (Eigen's, including its SSE2 quaternion product and normalization), with no
// fused multiply-add, so the results are the scalar path's bits.
#pragma once

#include "core/vec.hpp"

#include <cstddef>

namespace gouge {

/// The particle arrays the update reads and writes, and its constants.
struct LeapfrogArrays {
  const int* group;
  const double* mass;     ///< kg
  const double* inertia;  ///< kg m²
  const Vec3* force;      ///< N
  const Vec3* torque;     ///< N m
  Vec3* position;         ///< m
  Vec3* velocity;         ///< m/s
  Vec3* angular_velocity; ///< rad/s
  Vec3* rotation;         ///< rad
  Quat* orientation;
  double dt;             ///< s
  double cell_x, cell_z; ///< m, periodic lengths
};

/// Particles p .. p + 3 updated as integrate_leapfrog's scalar loop would, when all four
/// are free, none crosses a periodic face and none turns by 1e-3 rad or more in the step
/// (the trigonometric path); otherwise nothing is written and the answer is false (the
/// caller takes the four one by one). Only call it where simd::supports(simd::Lanes::avx2).
bool integrate_four_avx2(const LeapfrogArrays& a, std::ptrdiff_t p);

} // namespace gouge
