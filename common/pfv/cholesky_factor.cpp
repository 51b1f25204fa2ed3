#include "pfv/cholesky_factor.hpp"

#include "core/errors.hpp"
#include "core/large_blocks.hpp"

#include <cholmod.h>
#include <chrono>
#include <cstring>
#include <mutex>
#include <string>

namespace gouge::pfv {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
/// CHOLMOD allocates through SuiteSparse's global hooks: point them, once and before any
/// CHOLMOD allocation, at large_blocks (huge pages for the factor, which every remesh frees
/// and allocates anew). Never changed back, so every block is freed by the allocator that
/// made it.
void use_large_blocks_for_cholmod() {
  static std::once_flag once;
  std::call_once(once, [] {
    SuiteSparse_config.malloc_func = large_block_malloc;
    SuiteSparse_config.calloc_func = large_block_calloc;
    SuiteSparse_config.realloc_func = large_block_realloc;
    SuiteSparse_config.free_func = large_block_free;
  });
}
} // namespace

CholeskyFactor::CholeskyFactor() : common_(new cholmod_common) {
  use_large_blocks_for_cholmod();
  cholmod_start(common_);
  common_->supernodal = CHOLMOD_SUPERNODAL;
  common_->print = 0;
  common_->error_handler = nullptr;
  // METIS nested dissection: on the periodic pore network it gives 2.4 times
  // less fill and 6 times fewer flops than AMD (12k spheres: 11.6M vs 28M
  // non-zeros), and CHOLMOD's default would try AMD first.
  common_->nmethods = 1;
  common_->method[0].ordering = CHOLMOD_METIS;
  common_->postorder = 1;
}

CholeskyFactor::~CholeskyFactor() {
  if (factor_) cholmod_free_factor(&factor_, common_);
  if (x_) cholmod_free_dense(&x_, common_);
  if (y_) cholmod_free_dense(&y_, common_);
  if (e_) cholmod_free_dense(&e_, common_);
  cholmod_finish(common_);
  delete common_;
}

double CholeskyFactor::factor_nonzeros() const {
  if (!factor_) return 0;
  if (factor_->is_super) return static_cast<double>(factor_->xsize);
  return static_cast<double>(factor_->nzmax);
}

std::vector<int> CholeskyFactor::ordering() const {
  if (!factor_) return {};
  const int* perm = static_cast<const int*>(factor_->Perm);
  return std::vector<int>(perm, perm + n_);
}

namespace {
cholmod_sparse* to_cholmod(const LowerCsc& a, cholmod_common* common) {
  const auto nnz = static_cast<std::size_t>(a.column_start[a.n]);
  cholmod_sparse* m = cholmod_allocate_sparse(a.n, a.n, nnz, 1, 1, -1, CHOLMOD_REAL, common);
  if (!m) throw NumericalError("pfv: CHOLMOD: cannot allocate the pressure matrix");
  std::memcpy(m->p, a.column_start.data(), sizeof(int) * (a.n + 1));
  std::memcpy(m->i, a.row.data(), sizeof(int) * nnz);
  std::memcpy(m->x, a.value.data(), sizeof(double) * nnz);
  return m;
}
} // namespace

void CholeskyFactor::factorize(const LowerCsc& a, double* analysis_seconds,
                               double* factorization_seconds, const std::vector<int>* ordering) {
  factored_ = false;
  double_current_ = false;
  substitution_.release_single();
  const bool same_pattern =
      factor_ && a.n == n_ && a.column_start == pattern_start_ && a.row == pattern_row_;
  if (!same_pattern) {
    cholmod_sparse* m = to_cholmod(a, common_);
    const auto t0 = std::chrono::steady_clock::now();
    if (factor_) cholmod_free_factor(&factor_, common_);
    if (ordering && static_cast<int>(ordering->size()) == a.n) {
      common_->method[0].ordering = CHOLMOD_GIVEN;
      factor_ = cholmod_analyze_p(m, const_cast<int*>(ordering->data()), nullptr, 0, common_);
      common_->method[0].ordering = CHOLMOD_METIS;
      if (factor_ && metis_flops_per_unknown_ > 0 &&
          common_->fl > kGivenOrderingMaxFlops * metis_flops_per_unknown_ * a.n)
        cholmod_free_factor(&factor_, common_);
    }
    if (!factor_) {
      factor_ = cholmod_analyze(m, common_);
      if (factor_) metis_flops_per_unknown_ = common_->fl / a.n;
      ++metis_orderings_;
    }
    ++analyses_;
    cholmod_free_sparse(&m, common_);
    if (analysis_seconds) *analysis_seconds += seconds_since(t0);
    if (!factor_)
      throw NumericalError("pfv: CHOLMOD analysis failed (status " +
                           std::to_string(common_->status) + ")");
    n_ = a.n;
    pattern_start_ = a.column_start;
    pattern_row_ = a.row;
    substitution_.setup(*factor_); // the structure and its two-set split (no values read)
  }
  if (!single_factorization_) {
    matrix_ = LowerCsc();
    factorize_double(a, factorization_seconds);
    if (keep_single_) substitution_.setup_single(*factor_);
    factored_ = true;
    return;
  }
  matrix_ = a;
  const auto t1 = std::chrono::steady_clock::now();
  const std::array<const std::vector<std::int32_t>*, 3> sets{
      &substitution_.set(0), &substitution_.set(1), &substitution_.set(2)};
  const int failed = factorize_single(*factor_, a, sets, single_work_);
  if (failed < 0) substitution_.setup_single(*factor_, single_work_.data());
  decltype(single_work_)().swap(single_work_);
  if (factorization_seconds) *factorization_seconds += seconds_since(t1);
  if (failed >= 0) {
    // Not definite at float's precision: the double factor, and its rounded copy.
    ++single_fallbacks_;
    ++single_pivot_failures_;
    factorize_double(a, factorization_seconds);
    substitution_.setup_single(*factor_);
  }
  factored_ = true;
}

void CholeskyFactor::factorize_double(const LowerCsc& a, double* factorization_seconds) {
  cholmod_sparse* m = to_cholmod(a, common_);
  const auto t1 = std::chrono::steady_clock::now();
  const int ok = cholmod_factorize(m, factor_, common_);
  if (factorization_seconds) *factorization_seconds += seconds_since(t1);
  cholmod_free_sparse(&m, common_);
  if (!ok || common_->status == CHOLMOD_NOT_POSDEF ||
      factor_->minor < static_cast<std::size_t>(a.n))
    throw NumericalError("pfv: CHOLMOD factorization of the pressure matrix failed (not positive "
                         "definite at column " +
                         std::to_string(factor_->minor) + " of " + std::to_string(a.n) + ")");
  double_current_ = true;
}

void CholeskyFactor::ensure_double_factor() {
  if (!ready()) throw NumericalError("pfv: pressure solve without a factor");
  if (double_current_) return;
  ++single_fallbacks_;
  factorize_double(matrix_, nullptr);
  substitution_.setup_single(*factor_);
}

void CholeskyFactor::solve(const double* b, double* x) {
  ensure_double_factor();
  substitution_.solve(*factor_, b, x);
}

void CholeskyFactor::solve_single(const double* b, double* x) {
  if (!ready()) throw NumericalError("pfv: pressure solve without a factor");
  substitution_.solve_single(*factor_, b, x);
}

void CholeskyFactor::solve_single_permuted(const double* b, double* x) {
  if (!ready()) throw NumericalError("pfv: pressure solve without a factor");
  substitution_.solve_single_permuted(*factor_, b, x);
}

void CholeskyFactor::cholmod_reference_solve(const double* b, double* x) {
  ensure_double_factor();
  cholmod_dense rhs;
  rhs.nrow = static_cast<std::size_t>(n_);
  rhs.ncol = 1;
  rhs.nzmax = static_cast<std::size_t>(n_);
  rhs.d = static_cast<std::size_t>(n_);
  rhs.x = const_cast<double*>(b);
  rhs.z = nullptr;
  rhs.xtype = CHOLMOD_REAL;
  rhs.dtype = CHOLMOD_DOUBLE;
  if (!cholmod_solve2(CHOLMOD_A, factor_, &rhs, nullptr, &x_, nullptr, &y_, &e_, common_))
    throw NumericalError("pfv: CHOLMOD solve failed");
  std::memmove(x, x_->x, sizeof(double) * static_cast<std::size_t>(n_));
}

} // namespace gouge::pfv
