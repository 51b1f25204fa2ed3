// Bit-for-bit comparison of the physical state of two checkpoints.
#pragma once

#include "core/scene.hpp"

#include <gtest/gtest.h>

namespace gouge::testing {

/// Every particle, plate and contact quantity identical to the bit, and the same clock.
inline void expect_same_state(const Scene& a, const Scene& b) {
  ASSERT_EQ(a.particles.size(), b.particles.size());
  EXPECT_EQ(a.clock.step, b.clock.step);
  EXPECT_EQ(a.clock.time, b.clock.time);
  std::size_t differing = 0;
  const auto& A = a.particles;
  const auto& B = b.particles;
  for (std::size_t p = 0; p < A.size(); ++p) {
    differing += A.position[p] != B.position[p] || A.velocity[p] != B.velocity[p] ||
                 A.angular_velocity[p] != B.angular_velocity[p] ||
                 A.orientation[p].coeffs() != B.orientation[p].coeffs() ||
                 A.rotation[p] != B.rotation[p] || A.group[p] != B.group[p];
  }
  EXPECT_EQ(differing, 0u) << "particles whose state differs";
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(a.plates[k].position, b.plates[k].position) << "plate " << k;
    EXPECT_EQ(a.plates[k].velocity, b.plates[k].velocity) << "plate " << k;
  }
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  std::size_t contact_diff = 0;
  for (std::size_t c = 0; c < a.contacts.size(); ++c) {
    const auto &x = a.contacts[c], &y = b.contacts[c];
    contact_diff += x.i != y.i || x.j != y.j || x.normal_force != y.normal_force ||
                    x.shear_force != y.shear_force || x.normal != y.normal;
  }
  EXPECT_EQ(contact_diff, 0u) << "contacts that differ";
}

} // namespace gouge::testing
