// The leapfrog update's AVX2 path (dem/leapfrog_lanes.hpp, four free particles at a time)
// against its scalar path: positions, velocities, spins, orientations and accumulated
// rotations must be the same bits after every step, since the update takes the AVX2 path
// wherever the processor has it and results may not depend on the machine. The particles
// mix every case the AVX2 path must hand back to the scalar one (glued particles, periodic
// crossings, turns past the series' range) with the ordinary ones it takes, and include
// particles that do not turn at all (their orientation must stay as it is). Also the
// glued particles' forces collected for their plates.
#include "core/simd.hpp"
#include "dem/leapfrog.hpp"
#include "same_bits.hpp"

#include <bit>
#include <cstdint>
#include <gtest/gtest.h>
#include <random>

using namespace gouge;
using gouge::testing::same_bits;

namespace {

Scene mixed_particles(std::size_t n) {
  Scene s;
  s.cell.size = Vec3(4e-3, 4e-3, 3e-3);
  s.clock.dt = 2e-8;
  s.particles.resize(n);
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1, 1), unit(0, 1);
  auto& P = s.particles;
  for (std::size_t p = 0; p < n; ++p) {
    const double r = 1e-4 * (1 + 0.3 * u(rng));
    P.radius[p] = r;
    P.mass[p] = 2600.0 * 4.0 / 3.0 * M_PI * r * r * r;
    P.inertia[p] = 0.4 * P.mass[p] * r * r;
    P.position[p] = Vec3(unit(rng) * 4e-3, unit(rng) * 4e-3, unit(rng) * 3e-3);
    P.velocity[p] = 0.1 * Vec3(u(rng), u(rng), u(rng));
    P.angular_velocity[p] = 1e3 * Vec3(u(rng), u(rng), u(rng)); // turns of ~2e-5 rad
    P.force[p] = 1e-2 * Vec3(u(rng), u(rng), u(rng));
    P.torque[p] = 1e-7 * Vec3(u(rng), u(rng), u(rng));
    P.orientation[p] = Quat(u(rng), u(rng), u(rng), u(rng)).normalized();
    P.rotation[p] = Vec3(u(rng), u(rng), u(rng));
    const int kind = static_cast<int>(p % 97);
    if (kind == 5) P.group[p] = static_cast<int>(Group::BottomPlate);
    if (kind == 17) P.group[p] = static_cast<int>(Group::TopPlate);
    if (kind >= 70 && kind < 78) // a run of glued ones, both plates, whole groups of four
      P.group[p] = static_cast<int>(kind % 2 ? Group::TopPlate : Group::BottomPlate);
    if (kind == 29) P.position[p].x() = 4e-3 * (1 - 1e-9);        // crosses x = L at once
    if (kind == 41) P.position[p].z() = 1e-12;                    // and z = 0, if v_z < 0
    if (kind == 53) P.angular_velocity[p] = 1e5 * Vec3(1, -1, 1); // 3.5e-3 rad: trig path
    if (kind == 67) {                                             // does not turn
      P.angular_velocity[p].setZero();
      P.torque[p].setZero();
    }
  }
  s.plates[kBottom].velocity = Vec3(0, 0, 0);
  s.plates[kTop].velocity = Vec3(0.02, -1e-4, 0);
  return s;
}

} // namespace

TEST(LeapfrogLanes, MatchTheScalarUpdateBitForBit) {
  if (!simd::supports(simd::Lanes::avx2)) GTEST_SKIP() << "no AVX2 on this processor";
  // 4,003 particles: a tail of three that no group of four covers.
  Scene lanes = mixed_particles(4003), scalar = lanes;
  for (int step = 0; step < 50; ++step) {
    integrate_leapfrog(lanes, LeapfrogPath::best);
    integrate_leapfrog(scalar, LeapfrogPath::scalar);
    const auto &A = lanes.particles, &B = scalar.particles;
    ASSERT_TRUE(same_bits(A.position, B.position)) << "step " << step;
    ASSERT_TRUE(same_bits(A.velocity, B.velocity)) << "step " << step;
    ASSERT_TRUE(same_bits(A.angular_velocity, B.angular_velocity)) << "step " << step;
    ASSERT_TRUE(same_bits(A.orientation, B.orientation)) << "step " << step;
    ASSERT_TRUE(same_bits(A.rotation, B.rotation)) << "step " << step;
  }
  // The cases are there: crossings were wrapped back inside, and the particles that do
  // not turn kept their orientation.
  const Scene start = mixed_particles(4003);
  for (std::size_t p = 29; p < 4003; p += 97) {
    EXPECT_GE(lanes.particles.position[p].x(), 0);
    EXPECT_LT(lanes.particles.position[p].x(), lanes.cell.size.x());
  }
  for (std::size_t p = 67; p < 4003; p += 97)
    for (int c = 0; c < 4; ++c)
      EXPECT_EQ(std::bit_cast<std::uint64_t>(lanes.particles.orientation[p].coeffs()[c]),
                std::bit_cast<std::uint64_t>(start.particles.orientation[p].coeffs()[c]));
}

// collect_glued_forces skips free particles eight at a time: the plates must still get
// every glued particle's force, summed in particle order (the same bits as a plain loop
// over all particles), whatever the glued ones' places: runs of them, lone ones at the
// edges of a block of eight, and in the tail past the last full block; and more of them
// than one chunk of its list (256 per plate) holds.
TEST(GluedForces, EveryGluedParticleInParticleOrder) {
  Scene s = mixed_particles(2003); // 250 blocks of eight and a tail of three
  auto& P = s.particles;
  std::fill(P.group.begin(), P.group.end(), static_cast<int>(Group::Free));
  for (std::size_t p : {0ul, 7ul, 8ul, 15ul, 100ul, 2001ul, 2002ul})
    P.group[p] = static_cast<int>(Group::BottomPlate);
  for (std::size_t p = 500; p < 540; ++p)
    P.group[p] = static_cast<int>(p % 3 ? Group::TopPlate : Group::BottomPlate);
  for (std::size_t p = 1000; p < 1900; ++p) // 360 of each plate, 180 free, mixed
    P.group[p] = static_cast<int>(p % 5 == 0  ? Group::Free
                                  : p % 5 < 3 ? Group::TopPlate
                                              : Group::BottomPlate);
  P.group[1999] = static_cast<int>(Group::TopPlate);
  const Vec3 start[2] = {Vec3(1, 2, 3), Vec3(-4, 5, -6)};
  s.plates[kBottom].force = start[kBottom];
  s.plates[kTop].force = start[kTop];
  collect_glued_forces(s);
  Vec3 expected[2] = {start[kBottom], start[kTop]};
  Vec3 sum[2] = {Vec3::Zero(), Vec3::Zero()};
  for (std::size_t p = 0; p < P.size(); ++p)
    if (const int plate = Scene::plate_of_group(P.group[p]); plate >= 0) sum[plate] += P.force[p];
  expected[kBottom] += sum[kBottom];
  expected[kTop] += sum[kTop];
  for (int k : {kBottom, kTop})
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(std::bit_cast<std::uint64_t>(s.plates[k].force[c]),
                std::bit_cast<std::uint64_t>(expected[k][c]))
          << "plate " << k << " component " << c;
}
