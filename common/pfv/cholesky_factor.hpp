// Sparse Cholesky factor of a symmetric positive definite matrix (CHOLMOD,
// supernodal). The symbolic analysis (fill-reducing ordering) is kept and
// reused when the next matrix has the same pattern; the numeric factor is
// reused for every solve until the next factorize().
#pragma once

#include "pfv/lower_csc.hpp"
#include "pfv/single_cholesky.hpp"
#include "pfv/supernodal_solve.hpp"

#include <cstdint>
#include <vector>

struct cholmod_common_struct;
struct cholmod_factor_struct;
struct cholmod_dense_struct;

namespace gouge::pfv {

class CholeskyFactor {
public:
  /// A carried-over ordering is kept while its factorization costs at most this
  /// much more than METIS's last one did (per unknown). Its fill grows with each
  /// carry during fast slip (paper packing, a remesh every ~200 steps: flops 1.04,
  /// 1.11, 1.20 times METIS's after one, two, three carries; the factor's values
  /// about 60% of that excess). Each carry saves a METIS ordering (~0.5 s there),
  /// each percent more values costs a percent more per solve (~8 ms, every step):
  /// 1.15, about 9% more values, is where the two meet for a remesh every ~600 steps.
  static constexpr double kGivenOrderingMaxFlops = 1.15;

  CholeskyFactor();
  ~CholeskyFactor();
  CholeskyFactor(const CholeskyFactor&) = delete;
  CholeskyFactor& operator=(const CholeskyFactor&) = delete;

  /// Factorizes A. Throws NumericalError if A is not positive definite.
  /// Adds the wall-clock seconds of the analysis and the numeric factorization.
  /// A new pattern is ordered by METIS, or by `ordering` when given (the
  /// unknowns in elimination order, e.g. carried over from the previous mesh);
  /// a given ordering whose factor would need more than kGivenOrderingMaxFlops
  /// times the flops per unknown of the last METIS factor is dropped for METIS.
  void factorize(const LowerCsc& a, double* analysis_seconds = nullptr,
                 double* factorization_seconds = nullptr,
                 const std::vector<int>* ordering = nullptr);
  /// The elimination order of the current factor: unknown at each position.
  std::vector<int> ordering() const;
  /// x = A^-1 b with the current factor (b and x of size n; they may alias),
  /// by SupernodalSolve: bit-identical on one thread and two.
  void solve(const double* b, double* x);
  /// Keep a single-precision copy of each new factor for solve_single() (from
  /// the next factorize(); off by default).
  void keep_single_precision(bool keep) { keep_single_ = keep; }
  bool keeps_single_precision() const { return keep_single_ || single_factorization_; }
  /// From the next factorize(): factorize in single precision only (single_cholesky.hpp),
  /// on CHOLMOD's symbolic analysis; solve_single() then uses that factor, and no double
  /// factor exists. The double one is made (CHOLMOD) only when needed, and counted in
  /// single_fallbacks(): at once if the single factorization meets a pivot that is not
  /// positive; at the first solve() or cholmod_reference_solve() (the mixed solve's
  /// fallback when its corrections did not converge). From then until the next
  /// factorize() the single copy is the double factor rounded, as with
  /// keep_single_precision(): a matrix that defeated the float factor once is solved
  /// the way the double-factor mixed mode solves it.
  void set_single_factorization(bool single) { single_factorization_ = single; }
  bool single_factorization() const { return single_factorization_; }
  /// Double factorizations made in single-factorization mode (see set_single_factorization).
  std::int64_t single_fallbacks() const { return single_fallbacks_; }
  /// Of those, the ones a pivot failure of the single factorization caused.
  std::int64_t single_pivot_failures() const { return single_pivot_failures_; }
  /// Whether the current factor has its double values (always outside single mode).
  bool has_double_factor() const { return ready() && double_current_; }
  /// x ~ A^-1 b by the single-precision copy (about 7 significant digits; see
  /// SupernodalSolve::solve_single), bit-identical on one thread and two.
  void solve_single(const double* b, double* x);
  /// The same with b and x in elimination order (position k holds unknown ordering()[k]).
  void solve_single_permuted(const double* b, double* x);
  /// The same by CHOLMOD's own cholmod_solve2 (BLAS per supernode, one
  /// thread): the reference the substitution is tested against.
  void cholmod_reference_solve(const double* b, double* x);
  const SupernodalSolve& substitution() const { return substitution_; }

  /// The reference of the ordering test (restart state: the test must decide
  /// the same way after a restart). 0: no METIS factor yet, given orderings kept.
  double metis_flops_per_unknown() const { return metis_flops_per_unknown_; }
  void set_metis_flops_per_unknown(double f) { metis_flops_per_unknown_ = f; }

  /// Symbolic analyses so far, and how many of them METIS ordered (the others
  /// took the given ordering).
  std::int64_t analyses() const { return analyses_; }
  std::int64_t metis_orderings() const { return metis_orderings_; }

  bool ready() const { return factor_ != nullptr && factored_; }
  int size() const { return n_; }
  /// Non-zeros of the factor L.
  double factor_nonzeros() const;

private:
  /// CHOLMOD's numeric factorization of `a` on the current analysis; throws if not definite.
  void factorize_double(const LowerCsc& a, double* factorization_seconds);
  /// The double factor for solve(), made now in single mode (counted) if missing.
  void ensure_double_factor();

  cholmod_common_struct* common_ = nullptr;
  cholmod_factor_struct* factor_ = nullptr;
  cholmod_dense_struct* x_ = nullptr;
  cholmod_dense_struct* y_ = nullptr;
  cholmod_dense_struct* e_ = nullptr;
  int n_ = 0;
  bool factored_ = false;
  bool keep_single_ = false;
  bool single_factorization_ = false;
  bool double_current_ = false; ///< factor_'s values are the current matrix's factor
  LowerCsc matrix_;             ///< the factorized matrix, single mode only (its fallback)
  SingleValues single_work_;    ///< the single factorization's values, CHOLMOD's layout
  std::int64_t single_fallbacks_ = 0, single_pivot_failures_ = 0;
  std::vector<int> pattern_start_, pattern_row_; ///< pattern of the analysed matrix
  double metis_flops_per_unknown_ = 0;           ///< of the last METIS analysis
  std::int64_t analyses_ = 0, metis_orderings_ = 0;
  SupernodalSolve substitution_; ///< the solves, on two cores
};

} // namespace gouge::pfv
