// The progress line on stderr: what it shows, how often, and silence with --quiet.
#include "io/progress.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <regex>
#include <thread>

namespace gouge {
namespace {

using ::testing::internal::CaptureStderr;
using ::testing::internal::GetCapturedStderr;

void busy(int ms) {
  std::this_thread::sleep_for(std::chrono::milliseconds(ms));
}

// Why: the line format is what users watch: label, step/total, simulated time, rate, ETA, extra.
TEST(Progress, LineShowsStepTimeRateEta) {
  CaptureStderr();
  Progress p("shear", 2000000, false, 0.0);
  p.update(100000, 1.0e-3);
  busy(20);
  p.update(120000, 3.19e-3, "tau=3.1e6 Pa");
  const std::string out = GetCapturedStderr();
  const std::regex line(R"(\[shear\] step 120000/2000000  t=3\.19e-03 s  [0-9.e+-]+ steps/s  )"
                        R"(ETA [0-9dhms]+  tau=3\.1e6 Pa\n)");
  EXPECT_TRUE(std::regex_search(out, line)) << out;
}

// Why: with an unknown total there is nothing to estimate, so no ETA.
TEST(Progress, NoEtaWithoutTotal) {
  CaptureStderr();
  Progress p("compact", 0, false, 0.0);
  p.update(1, 0.0);
  busy(5);
  p.update(500, 2.0e-4);
  const std::string out = GetCapturedStderr();
  EXPECT_NE(out.find("[compact] step 500  t=2.00e-04 s  "), std::string::npos) << out;
  EXPECT_EQ(out.find("ETA"), std::string::npos) << out;
  EXPECT_EQ(out.find("/0"), std::string::npos) << out;
}

// Why: --quiet must print nothing at all, not even the final line.
TEST(Progress, QuietPrintsNothing) {
  CaptureStderr();
  Progress p("shear", 100, true, 0.0);
  for (int s = 0; s < 100; ++s)
    p.update(s, s * 1e-6);
  p.finish(100, 1e-4);
  EXPECT_EQ(GetCapturedStderr(), "");
}

// Why: lines are rate-limited by the interval (a line per step would flood the terminal),
// and finish() always reports the mean rate.
TEST(Progress, IntervalLimitsLinesAndFinishShowsMeanRate) {
  CaptureStderr();
  Progress p("inject", 1000, false, 3600.0);
  p.update(0, 0.0);
  busy(5);
  for (int s = 1; s <= 1000; ++s)
    p.update(s, s * 1e-6);
  p.finish(1000, 1e-3, "critical_pressure=2e5 Pa");
  const std::string out = GetCapturedStderr();
  EXPECT_EQ(out.find("] step "), std::string::npos) << out;
  const std::regex done(R"(^\[inject\] done: step 1000  t=1\.00e-03 s  wall [0-9dhms]+  mean )"
                        R"([0-9.e+-]+ steps/s  critical_pressure=2e5 Pa\n$)");
  EXPECT_TRUE(std::regex_search(out, done)) << out;
  EXPECT_GT(p.elapsed(), 0.0);
}

} // namespace
} // namespace gouge
