// The slip onset of an injection series (dem/analysis_slip_onset) on a synthetic series
// whose crossing points are known in closed form.
#include "dem/analysis_slip_onset.hpp"

#include <cmath>
#include <gtest/gtest.h>

using namespace gouge;

namespace {

// Twelve rows, two per pressure level (0, 0.1, ..., 0.5 MPa), row r ending at t = r + 1 s,
// the mean pore pressure rising as 50 kPa/s. Level 0 holds a start transient (-0.3 and
// 0.5 m/s) that must not count; the creep is 0.01 m/s in levels 1-4 and in the first row of
// level 5; the last row slips at 1 m/s, 100 times the creep.
InjectionRows synthetic() {
  InjectionRows s;
  for (int r = 0; r < 12; ++r) {
    s.time.push_back(r + 1.0);
    s.imposed_pressure.push_back(0.1e6 * (r / 2));
    s.mean_pore_pressure.push_back(50e3 * (r + 1.0));
    s.slip_velocity.push_back(r == 0 ? -0.3 : r == 1 ? 0.5 : r == 11 ? 1.0 : 0.01);
  }
  return s;
}

} // namespace

// log v is interpolated between rows 10 (0.01 m/s) and 11 (1 m/s): 10 × creep = 0.1 m/s is
// reached halfway (log 10 / log 100), at t = 11.5 s, where the pore pressure is 575 kPa.
// Exact in binary up to the logarithms' rounding: 1e-9 relative.
TEST(SlipOnset, TenTimesTheCreepInterpolatedInLogVelocity) {
  const SlipOnset o = slip_onset(synthetic(), 10);
  ASSERT_TRUE(o.found);
  EXPECT_EQ(o.row, 11u);
  EXPECT_DOUBLE_EQ(o.creep_velocity, 0.01);
  EXPECT_NEAR(o.time, 11.5, 1e-9);
  EXPECT_NEAR(o.mean_pore_pressure, 575e3, 1e-3);
  EXPECT_DOUBLE_EQ(o.imposed_pressure, 0.5e6);
}

// A fixed threshold: the first armed row above it. 0.4 m/s is passed by the start transient
// (row 1, level 0, not armed) and next by row 11; 0.05 m/s is crossed at
// t = 11 + log 5 / log 100; 2 m/s is never reached.
TEST(SlipOnset, FixedThresholdsIgnoreTheFirstLevel) {
  const InjectionRows s = synthetic();
  const SlipOnset a = slip_at_threshold(s, 0.4);
  ASSERT_TRUE(a.found);
  EXPECT_EQ(a.row, 11u);
  const SlipOnset b = slip_at_threshold(s, 0.05);
  ASSERT_TRUE(b.found);
  const double t = 11 + std::log(5.0) / std::log(100.0);
  EXPECT_NEAR(b.time, t, 1e-9);
  EXPECT_NEAR(b.mean_pore_pressure, 50e3 * t, 1e-3);
  EXPECT_FALSE(slip_at_threshold(s, 2.0).found);
}

// The creep reference comes only from completed levels: with the fast row moved to the
// first row of level 1 there is no completed armed level yet, so no onset can be named,
// although a fixed threshold still fires there.
TEST(SlipOnset, NoOnsetBeforeAnArmedLevelIsComplete) {
  InjectionRows s = synthetic();
  s.slip_velocity.assign(12, 0.01);
  s.slip_velocity[2] = 1.0;
  EXPECT_FALSE(slip_onset(s, 10).found);
  EXPECT_TRUE(slip_at_threshold(s, 0.1).found);
}

// A relaxed layer's levels: each pressure step sends a slip pulse (1.4e-2 m/s, decaying),
// then the layer slips back a little for the rest of the level, as the 1,600-sphere demo
// layer does at 0.6 τ_ss. Six rows per level, levels 0-6, the run-away at 0.2 m/s in the
// second row of level 6. The creep is the median of the levels' means, (0.014 + 0.006 +
// 0.002 − 3 × 0.0005) / 6 = 0.0034167 m/s: its tenfold is above every pulse, so the onset
// is the run-away. (The median row of a level is 0.00075 m/s, whose tenfold the pulse of
// level 2 passes: that reference fired at 0.2 MPa on the demo layer, the run-away at 1.9.)
TEST(SlipOnset, PulsesAfterEachPressureStepAreNotAnOnset) {
  const double pulse[6] = {0.014, 0.006, 0.002, -0.0005, -0.0005, -0.0005};
  InjectionRows s;
  for (int r = 0; r < 42; ++r) {
    s.time.push_back(r + 1.0);
    s.imposed_pressure.push_back(0.1e6 * (r / 6));
    s.mean_pore_pressure.push_back(0.1e6 * (r / 6));
    s.slip_velocity.push_back(r == 37 ? 0.2 : pulse[r % 6]);
  }
  const SlipOnset o = slip_onset(s, 10);
  ASSERT_TRUE(o.found);
  EXPECT_EQ(o.row, 37u);
  EXPECT_NEAR(o.creep_velocity, 0.0205 / 6, 1e-15);
  EXPECT_DOUBLE_EQ(o.imposed_pressure, 0.6e6);
}

// The creep of a level is its slip over its duration: rows of unequal length weigh by
// their intervals. Level 1 has a 1 s row at 0.03 m/s and a 3 s row at 0.01 m/s, a mean of
// 0.015 m/s (the rows' plain average would be 0.02); level 2 starts with 0.16 m/s, above
// 10 × 0.015 and below 10 × 0.02.
TEST(SlipOnset, ALevelsCreepIsItsSlipOverItsDuration) {
  InjectionRows s;
  s.time = {1, 2, 3, 6, 7, 8};
  s.imposed_pressure = {0, 0, 0.1e6, 0.1e6, 0.2e6, 0.2e6};
  s.mean_pore_pressure = {0, 0, 0.1e6, 0.1e6, 0.2e6, 0.2e6};
  s.slip_velocity = {0.01, 0.01, 0.03, 0.01, 0.16, 0.16};
  const SlipOnset o = slip_onset(s, 10);
  ASSERT_TRUE(o.found);
  EXPECT_EQ(o.row, 4u);
  EXPECT_NEAR(o.creep_velocity, 0.015, 1e-15);
}
