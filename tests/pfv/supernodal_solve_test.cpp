// The pressure solve's own forward and backward substitution (two subtrees of
// the elimination tree side by side) against CHOLMOD's cholmod_solve2 on the
// same factor, and its independence of the thread count.
#include "core/errors.hpp"
#include "pfv/cholesky_factor.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <omp.h>
#include <random>

namespace gouge::pfv {
namespace {

/// The lower triangle of a periodic 7-point Laplacian on an s^3 grid plus a
/// random positive diagonal (the shape of the PFV system: an M-matrix whose
/// storage term keeps it definite), with random conductances.
LowerCsc grid_matrix(int s, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> conductance(0.5, 2.0), storage(1e-3, 1e-2);
  const int n = s * s * s;
  auto id = [s](int i, int j, int k) {
    return ((i + s) % s) + s * (((j + s) % s) + s * ((k + s) % s));
  };
  std::vector<std::vector<std::pair<int, double>>> cols(n);
  std::vector<double> diag(n, 0.0);
  for (int k = 0; k < s; ++k)
    for (int j = 0; j < s; ++j)
      for (int i = 0; i < s; ++i) {
        const int a = id(i, j, k);
        diag[a] += storage(rng);
        for (int b : {id(i + 1, j, k), id(i, j + 1, k), id(i, j, k + 1)}) {
          const double g = conductance(rng);
          diag[a] += g;
          diag[b] += g;
          cols[std::min(a, b)].push_back({std::max(a, b), -g});
        }
      }
  LowerCsc m;
  m.n = n;
  m.column_start.assign(n + 1, 0);
  for (int c = 0; c < n; ++c) {
    auto& e = cols[c];
    e.push_back({c, diag[c]});
    std::sort(e.begin(), e.end());
    for (const auto& [r, v] : e) {
      m.row.push_back(r);
      m.value.push_back(v);
    }
    m.column_start[c + 1] = static_cast<int>(m.row.size());
  }
  return m;
}

std::vector<double> multiply(const LowerCsc& m, const std::vector<double>& x) {
  std::vector<double> y(m.n, 0.0);
  for (int c = 0; c < m.n; ++c)
    for (int q = m.column_start[c]; q < m.column_start[c + 1]; ++q) {
      const int r = m.row[q];
      y[r] += m.value[q] * x[c];
      if (r != c) y[c] += m.value[q] * x[r];
    }
  return y;
}

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v)
    m = std::max(m, std::abs(x));
  return m;
}

// Both solves factor-substitute with the same L, so they differ by the order of
// the round-off only: 1e-10 relative is far above it (cond ~ 1e4 * 1e-16) and far
// below any error of the substitution itself (a wrong supernode gives O(1)).
TEST(SupernodalSolve, AgreesWithCholmodAndThreadCountChangesNoBit) {
  const LowerCsc a = grid_matrix(22, 7); // 10,648 unknowns: a branching nested dissection
  CholeskyFactor f;
  f.factorize(a);
  // The two sides really share work (in 3D nested dissection the separators at
  // the top hold a fixed fraction of the factor: 2/3 on this periodic grid).
  EXPECT_GT(f.substitution().top_share(), 0.0);
  EXPECT_LT(f.substitution().top_share(), 0.9);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> b(a.n);
  for (double& v : b)
    v = u(rng);

  std::vector<double> reference(a.n), one(a.n), two(a.n);
  f.cholmod_reference_solve(b.data(), reference.data());
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  f.solve(b.data(), one.data());
  omp_set_num_threads(2);
  f.solve(b.data(), two.data());
  omp_set_num_threads(threads);

  const double scale = max_abs(reference);
  double worst = 0;
  for (int k = 0; k < a.n; ++k)
    worst = std::max(worst, std::abs(one[k] - reference[k]));
  EXPECT_LT(worst, 1e-10 * scale);
  std::vector<double> residual = multiply(a, one);
  for (int k = 0; k < a.n; ++k)
    residual[k] -= b[k];
  EXPECT_LT(max_abs(residual), 1e-10 * max_abs(b));
  EXPECT_EQ(one, two) << "the thread count changed the solution";

  // In place (b and x aliased), as the pressure solver calls it.
  std::vector<double> in_place = b;
  f.solve(in_place.data(), in_place.data());
  EXPECT_EQ(in_place, one);
}

// The single-precision copy of the factor solves the same system to about
// cond * 6e-8 (its values' round-off): below 1e-3 of the scale on this grid
// (cond ~ 5e3), and not to double precision (above 1e-12, or it would not be
// the single copy). One thread and two give the same bits.
TEST(SupernodalSolve, SingleCopySolvesToSinglePrecision) {
  const LowerCsc a = grid_matrix(22, 7);
  CholeskyFactor f;
  f.keep_single_precision(true);
  f.factorize(a);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> b(a.n);
  for (double& v : b)
    v = u(rng);
  std::vector<double> exact(a.n), one(a.n), two(a.n);
  f.solve(b.data(), exact.data());
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  f.solve_single(b.data(), one.data());
  omp_set_num_threads(2);
  f.solve_single(b.data(), two.data());
  omp_set_num_threads(threads);
  double worst = 0;
  for (int k = 0; k < a.n; ++k)
    worst = std::max(worst, std::abs(one[k] - exact[k]));
  const double scale = max_abs(exact);
  EXPECT_LT(worst, 1e-3 * scale);
  EXPECT_GT(worst, 1e-12 * scale);
  EXPECT_EQ(one, two) << "the thread count changed the single-precision solve";
}

TEST(SupernodalSolve, SingleCopyOnlyWhenAsked) {
  const LowerCsc a = grid_matrix(6, 1);
  CholeskyFactor f;
  f.factorize(a);
  std::vector<double> b(a.n, 1.0), x(a.n);
  EXPECT_THROW(f.solve_single(b.data(), x.data()), NumericalError);
}

} // namespace
} // namespace gouge::pfv
