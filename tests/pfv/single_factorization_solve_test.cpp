// The single-precision factorization (pfv/single_cholesky.hpp): a float32
// supernodal Cholesky on CHOLMOD's symbolic analysis, feeding the mixed solve's
// corrections, with the double factor made only when the float one fails.
#include "core/errors.hpp"
#include "pfv/cholesky_factor.hpp"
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

constexpr SolvePrecision kSingleFactor{true, 1e-8, 2, true};

/// Runs `f` with `threads` OpenMP threads and every loop on its parallel path.
template <typename F>
void with_threads(int threads, F&& f) {
  const int saved = omp_get_max_threads();
  setenv("GOUGE_MIN_PARALLEL_ITEMS", "1", 1);
  omp_set_num_threads(threads);
  f();
  omp_set_num_threads(saved);
  unsetenv("GOUGE_MIN_PARALLEL_ITEMS");
}

std::vector<double> random_vector(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> b(n);
  for (double& v : b)
    v = u(rng);
  return b;
}

double relative_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0, scale = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    d = std::max(d, std::abs(a[k] - b[k]));
    scale = std::max(scale, std::abs(b[k]));
  }
  return d / scale;
}

/// Relative difference of the float factor's solve from the double factor's, for a
/// random right-hand side; `f` in single-factorization mode, `exact` the double solve.
double single_factor_error(const Problem& p, double storage_scale) {
  std::vector<double> storage = p.storage;
  for (double& v : storage)
    v *= storage_scale;
  PressureSolver solver, reference;
  solver.set_precision(kSingleFactor);
  solver.prepare(p.net, storage, p.bc.plate_dirichlet);
  reference.set_precision({false});
  reference.prepare(p.net, storage, p.bc.plate_dirichlet);
  CholeskyFactor& f = solver.factor();
  EXPECT_FALSE(f.has_double_factor()) << "single mode made a double factor";
  const std::vector<double> b = random_vector(static_cast<std::size_t>(f.size()), 11);
  std::vector<double> single(b.size()), exact(b.size());
  f.solve_single(b.data(), single.data());
  EXPECT_EQ(f.single_fallbacks(), 0);
  reference.factor().solve(b.data(), exact.data());
  return relative_difference(single, exact);
}

// The float factor's solve against the double factor's. A float factorization is the
// exact factor of A + E with |E| <= c u |L||L'| (u = 6e-8), so the solve is off by
// about kappa(A) u, where kappa(A) is large when the conductances dominate the
// storage V_f / (K_f dt) on the diagonal (the Schur complements cancel). Water at the
// paper's step: measured 2.2e-5 (kappa ~ 400); the bound 1e-4 would catch a factor
// wrong anywhere (an error of order 1). With 1e4 times the storage, A is diagonally
// dominant (kappa ~ 1): measured 3e-7, bound 2e-6 (30 u), which an error in the float
// sums beyond round-off would break.
TEST(SingleFactorization, SolvesLikeTheDoubleFactorToSinglePrecision) {
  const Problem p = make_problem();
  const double paper = single_factor_error(p, 1.0);
  EXPECT_LT(paper, 1e-4);
  EXPECT_GT(paper, 0.0) << "the single solve should differ from the double one";
  EXPECT_LT(single_factor_error(p, 1e4), 2e-6);
}

// solve() needs the double factor, which single mode does not make: it is made at the
// first call (counted once) and gives the double solve's bits.
TEST(SingleFactorization, DoubleSolveMakesTheDoubleFactorOnce) {
  const Problem p = make_problem();
  PressureSolver solver, reference;
  solver.set_precision(kSingleFactor);
  solver.prepare(p.net, p.storage, p.bc.plate_dirichlet);
  reference.set_precision({false});
  reference.prepare(p.net, p.storage, p.bc.plate_dirichlet);
  CholeskyFactor& f = solver.factor();
  const std::vector<double> b = random_vector(static_cast<std::size_t>(f.size()), 11);
  std::vector<double> x(b.size()), exact(b.size());
  reference.factor().solve(b.data(), exact.data());
  f.solve(b.data(), x.data());
  f.solve(b.data(), x.data());
  EXPECT_TRUE(f.has_double_factor());
  EXPECT_EQ(f.single_fallbacks(), 1);
  EXPECT_EQ(f.single_pivot_failures(), 0);
  EXPECT_EQ(x, exact);
}

// The refinement from the float factor meets the tolerance without the double factor:
// each correction divides the backward error by about kappa(A) u (2e-5 here, see
// above), so two reach 1e-8 from the previous pressures. The pressures then agree with the double
// solve to 1e-6 of the 1 MPa scale, as the double-factor mixed solve does.
TEST(SingleFactorization, RefinementMeetsItsToleranceWithoutTheDoubleFactor) {
  const Problem p = make_problem();
  const std::vector<double> exact = solve(p, {false});
  PressureSolver solver;
  const std::vector<double> mixed = solve(p, kSingleFactor, 1, &solver);
  EXPECT_GE(solver.last_corrections(), 1);
  EXPECT_FALSE(solver.last_fell_back());
  EXPECT_LE(solver.last_backward_error(), 1e-8);
  EXPECT_EQ(solver.factorization_fallbacks(), 0);
  EXPECT_FALSE(solver.factor().has_double_factor());
  double d = 0;
  for (std::size_t c = 0; c < exact.size(); ++c)
    d = std::max(d, std::abs(mixed[c] - exact[c]));
  EXPECT_LT(d, 1e-6 * 1e6);
}

// With no correction allowed the refinement cannot meet its tolerance: the double
// factor is made (one fallback, counted) and its substitution gives the answer, the
// same bits as the double solve.
TEST(SingleFactorization, UnmetToleranceFallsBackToTheDoubleFactor) {
  const Problem p = make_problem();
  const std::vector<double> exact = solve(p, {false});
  PressureSolver solver;
  std::vector<double> x = solve(p, {true, 1e-8, 0, true}, 1, &solver);
  EXPECT_TRUE(solver.last_fell_back());
  EXPECT_EQ(solver.factorization_fallbacks(), 1);
  EXPECT_EQ(x, exact);
  solver.solve(p.net, p.old_pressure, p.volume_rate, p.bc, x); // the factor is kept
  EXPECT_EQ(solver.factorization_fallbacks(), 1);
}

/// A block-diagonal matrix: the identity with a 2 x 2 block [[1, 1], [1, 1 + delta]]
/// at unknowns (i, i + 1); definite for delta > 0, indefinite for delta < 0.
LowerCsc identity_with_block(int n, int i, double delta) {
  LowerCsc a;
  a.n = n;
  a.column_start.push_back(0);
  for (int j = 0; j < n; ++j) {
    a.row.push_back(j);
    a.value.push_back(j == i + 1 ? 1.0 + delta : 1.0);
    if (j == i) {
      a.row.push_back(i + 1);
      a.value.push_back(1.0);
    }
    a.column_start.push_back(static_cast<int>(a.row.size()));
  }
  return a;
}

// 1 + 1e-10 is 1 in float: the block's second pivot is 0 there, 1e-10 in double. The
// float factorization reports it, the double factor is made (counted as a pivot
// failure) and solves the system exactly: x = (1 + 1e10, -1e10) for b = (1, 0).
TEST(SingleFactorization, PivotFailureFallsBackToTheDoubleFactor) {
  CholeskyFactor f;
  f.set_single_factorization(true);
  const int n = 50, i = 20;
  f.factorize(identity_with_block(n, i, 1e-10));
  EXPECT_EQ(f.single_pivot_failures(), 1);
  EXPECT_EQ(f.single_fallbacks(), 1);
  EXPECT_TRUE(f.has_double_factor());
  std::vector<double> b(n, 0.0), x(n);
  b[i] = 1;
  f.solve(b.data(), x.data());
  EXPECT_EQ(f.single_fallbacks(), 1) << "the double factor was made twice";
  // Conditioned 4e10: the double answer to about 1e-16 x 4e10 relative.
  EXPECT_NEAR(x[i], 1 + 1e10, 1e10 * 1e-5);
  EXPECT_NEAR(x[i + 1], -1e10, 1e10 * 1e-5);
  // The single copy is then the double factor rounded (finite, usable).
  f.solve_single(b.data(), x.data());
  EXPECT_TRUE(std::isfinite(x[i]));
}

// A truly indefinite matrix fails in float and in double: the pivot failure is
// counted and the double factorization's error is raised, as without single mode.
TEST(SingleFactorization, IndefiniteMatrixIsCountedAndRefused) {
  CholeskyFactor f;
  f.set_single_factorization(true);
  EXPECT_THROW(f.factorize(identity_with_block(50, 20, -0.5)), NumericalError);
  EXPECT_EQ(f.single_pivot_failures(), 1);
  EXPECT_FALSE(f.ready());
}

// The two subtree sets are factorized side by side, set 1's updates of the top in a
// buffer of its own: the factor, and so every solve, has the same bits on one thread
// and two.
TEST(SingleFactorization, OneThreadAndTwoGiveTheSameBits) {
  const Problem p = make_problem();
  std::vector<double> x[2];
  for (int threads : {1, 2})
    with_threads(threads, [&] {
      PressureSolver solver;
      solver.set_precision(kSingleFactor);
      solver.prepare(p.net, p.storage, p.bc.plate_dirichlet);
      CholeskyFactor& f = solver.factor();
      const std::vector<double> b = random_vector(static_cast<std::size_t>(f.size()), 11);
      x[threads - 1].resize(b.size());
      f.solve_single(b.data(), x[threads - 1].data());
    });
  EXPECT_EQ(x[0], x[1]) << "the thread count changed the single-precision factor";
}

// The single-precision copy holds the top separators as M = [L11^-1; L21 L11^-1], whose
// products the sweeps split over two parts (issue 26, item 3). For the rounded double
// factor the inverse adds only the inverse's own round-off (cond(L11) u, L11 being
// well conditioned: sqrt of A's diagonal block's condition), so the single solve stays
// within 1e-5 of the double one (measured 3.0e-7, as 4.3e-7 without the inverses); the
// parts' outputs are disjoint and fixed, so one thread and two give the same bits.
TEST(SingleFactorization, TopByInversesOnTwoPartsKeepsAccuracyAndBits) {
  const Problem p = make_problem();
  std::vector<double> x[2], exact;
  for (int threads : {1, 2})
    with_threads(threads, [&] {
      PressureSolver solver;
      solver.set_precision({true}); // the double factor and its float copy
      solver.prepare(p.net, p.storage, p.bc.plate_dirichlet);
      CholeskyFactor& f = solver.factor();
      EXPECT_GE(f.substitution().top_split_supernodes(), 1u) << "no top supernode was split";
      const std::vector<double> b = random_vector(static_cast<std::size_t>(f.size()), 11);
      x[threads - 1].resize(b.size());
      exact.resize(b.size());
      f.solve_single(b.data(), x[threads - 1].data());
      f.solve(b.data(), exact.data());
    });
  EXPECT_LT(relative_difference(x[0], exact), 1e-5);
  EXPECT_EQ(x[0], x[1]) << "the thread count changed the top's two-part sweep";
}

} // namespace
} // namespace gouge::pfv
