// The mixed-precision pressure solve: a single-precision copy of the Cholesky
// factor corrects the previous pressures (iterative refinement) until the
// componentwise backward error meets the tolerance; the double substitution is
// the reference and the fallback.
#include "solve_problem.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <omp.h>
#include <random>

namespace gouge::pfv {
namespace {

using testing::make_problem;
using testing::Problem;
using testing::solve;

double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (std::size_t c = 0; c < a.size(); ++c)
    d = std::max(d, std::abs(a[c] - b[c]));
  return d;
}

// One correction divides the backward error by about 1e7 (single precision's
// round-off times a modest growth; here 1 -> 2e-7 -> 5e-14), so the solve
// meets 1e-8 in two corrections at most, without the double substitution. The
// pressures then agree with the double solve to 1e-6 of the 1 MPa scale: the
// forward error is the backward error times a small factor on this packing
// (0.5 Pa after the first correction's 2e-7), and one thread and two give the
// same bits.
TEST(MixedPrecisionSolve, MeetsItsToleranceAndAgreesWithTheDoubleSolve) {
  const Problem p = make_problem();
  const std::vector<double> exact = solve(p, {false});
  SolvePrecision mixed{true, 1e-8, 2};
  PressureSolver solver;
  const std::vector<double> one = solve(p, mixed, 1, &solver);
  EXPECT_GE(solver.last_corrections(), 1);
  EXPECT_FALSE(solver.last_fell_back());
  EXPECT_LE(solver.last_backward_error(), 1e-8);
  EXPECT_LT(max_difference(one, exact), 1e-6 * 1e6);
  EXPECT_EQ(solve(p, mixed, 2), one) << "the thread count changed the mixed solve";
}

// A tighter tolerance takes more corrections and gets closer to the double
// solve: 1e-6 is met by the first correction (2e-7), 1e-13 by the second
// (5e-14), which leaves the pressures within 1e-10 of the scale.
TEST(MixedPrecisionSolve, TighterToleranceTakesMoreCorrections) {
  const Problem p = make_problem();
  const std::vector<double> exact = solve(p, {false});
  PressureSolver loose, tight;
  const std::vector<double> a = solve(p, {true, 1e-6, 3}, 1, &loose);
  const std::vector<double> b = solve(p, {true, 1e-13, 3}, 1, &tight);
  EXPECT_FALSE(tight.last_fell_back());
  EXPECT_GT(tight.last_corrections(), loose.last_corrections());
  EXPECT_LT(max_difference(b, exact), 1e-10 * 1e6);
  EXPECT_LT(max_difference(b, exact), max_difference(a, exact));
}

// When the corrections cannot reach the tolerance (here none is allowed), the
// double substitution gives the answer: the same bits as the double solve.
TEST(MixedPrecisionSolve, FallsBackToTheDoubleSolve) {
  const Problem p = make_problem();
  const std::vector<double> exact = solve(p, {false});
  PressureSolver solver;
  const std::vector<double> x = solve(p, {true, 1e-8, 0}, 1, &solver);
  EXPECT_TRUE(solver.last_fell_back());
  EXPECT_EQ(solver.last_corrections(), 0);
  EXPECT_EQ(x, exact);
}

} // namespace
} // namespace gouge::pfv
