// The implicit pressure equation of the compressible PFV fluid (SI eq. 8,
// backward Euler), for all cells at once:
//   (zeta_i + sum_j k_ij) P_i - sum_j k_ij P_j = zeta_i P_i^{t-1} - dV_i/dt,
//   zeta_i = V_f,i / (K_f dt).
// Cells touching a plate with an imposed pressure are known (Dirichlet); every
// other boundary is no-flux. An optional macroscopic pressure gradient G adds
// the jump G . (s_x L_x, 0, s_z L_z) across the periodic faces, so that the
// pressure is P = G . x + (a periodic field). The matrix is SPD (an M-matrix);
// it is factorized once per remesh and reused for every solve until then.
#pragma once

#include "pfv/cholesky_factor.hpp"
#include "pfv/pore_network.hpp"

#include <array>
#include <span>
#include <vector>

namespace gouge::pfv {

struct PressureBoundary {
  std::array<bool, 2> plate_dirichlet{false, false}; ///< kBottom, kTop: pressure imposed
  std::array<double, 2> plate_pressure{0.0, 0.0};    ///< Pa, where imposed
  Vec3 gradient = Vec3::Zero(); ///< Pa/m, macroscopic gradient; x and z are used
};

/// Pressure at b's image minus pressure at a, for throat t (the drop from a to b is the negative).
double throat_pressure_jump(const PoreNetwork& net, std::size_t t, const Vec3& gradient);

/// How PressureSolver::solve() computes the pressures from the factor.
struct SolvePrecision {
  /// false: one double-precision substitution (the exact factor's answer).
  /// true: iterative refinement from the previous pressures, each correction by
  /// a single-precision copy of the factor (half the memory traffic), until the
  /// componentwise backward error max_i |b - A x|_i / (|A| |x| + |b|)_i is at
  /// most `tolerance`; a double substitution if `max_corrections` did not get
  /// there. A correction divides the backward error by about 1e7 (the single
  /// unit round-off); the double substitution reaches about 1e-15.
  bool mixed = false;
  double tolerance = 1e-8;
  int max_corrections = 2;
  /// Mixed mode only: factorize in single precision only (CholeskyFactor::
  /// set_single_factorization), about half the double factorization's time. The
  /// corrections then use that factor; when they do not reach `tolerance` in
  /// `max_corrections`, or the float factorization meets a pivot that is not positive,
  /// the double factor is made (counted in factorization_fallbacks()) and serves the
  /// double substitution and, until the next prepare(), the corrections.
  bool single_factorization = false;
};

class PressureSolver {
public:
  /// Takes effect at the next prepare().
  void set_precision(const SolvePrecision& p);
  /// The last solve's single-precision corrections, whether it ended with a
  /// double substitution, and its backward error (mixed mode only).
  int last_corrections() const { return last_corrections_; }
  bool last_fell_back() const { return last_fell_back_; }
  /// Double factorizations the single-factorization mode needed so far (see SolvePrecision).
  std::int64_t factorization_fallbacks() const { return factor_.single_fallbacks(); }
  double last_backward_error() const { return last_backward_error_; }

  /// Assembles and factorizes. storage[c] = zeta_c (m^3/Pa per fluid step, may
  /// be 0 for a steady problem); pinned_cell >= 0 also makes that cell known
  /// (P = 0), which removes the constant null space of a closed steady problem.
  /// `order` (optional, per cell) ranks the unknowns for elimination (e.g.
  /// the previous mesh's order carried to this one): the factor's fill-reducing
  /// ordering is then taken from it instead of computed by METIS.
  void prepare(const PoreNetwork& net, std::span<const double> storage,
               const std::array<bool, 2>& plate_dirichlet, std::int64_t pinned_cell = -1,
               double* assembly_seconds = nullptr, double* analysis_seconds = nullptr,
               double* factorization_seconds = nullptr, std::span<const double> order = {});
  /// Per cell, its position in the factor's elimination order (-1 if known).
  std::vector<double> elimination_order() const;

  /// Solves SI eq. 8 from the previous pressures and the fluid volume rates
  /// dV_c/dt (m^3/s) and writes every cell's pressure (known cells get their
  /// imposed value). `pressure` may be `old_pressure`.
  void solve(const PoreNetwork& net, std::span<const double> old_pressure,
             std::span<const double> volume_rate, const PressureBoundary& bc,
             std::span<double> pressure);

  bool prepared() const { return factor_.ready(); }
  /// The prepared system's factor (benchmarks time its substitutions directly).
  CholeskyFactor& factor() { return factor_; }
  /// True for the cells whose pressure is imposed in the prepared system.
  bool is_known(std::size_t cell) const { return row_[cell] < 0; }
  std::size_t unknowns() const { return static_cast<std::size_t>(factor_.size()); }
  double factor_nonzeros() const { return factor_.factor_nonzeros(); }
  double top_factor_share() const { return factor_.substitution().top_share(); }
  const std::array<bool, 2>& plate_dirichlet() const { return dirichlet_; }
  /// The factor's ordering reference (see CholeskyFactor), part of the restart state.
  double metis_flops_per_unknown() const { return factor_.metis_flops_per_unknown(); }
  void set_metis_flops_per_unknown(double f) { factor_.set_metis_flops_per_unknown(f); }
  /// Symbolic analyses of this solver, and those METIS ordered (see CholeskyFactor).
  std::int64_t analyses() const { return factor_.analyses(); }
  std::int64_t metis_orderings() const { return factor_.metis_orderings(); }

private:
  double known_value(const PoreNetwork& net, std::size_t cell, const PressureBoundary& bc) const;
  /// The right-hand side's boundary part (imposed pressures and the gradient's
  /// jumps), per unknown, and every known cell's pressure: fixed until the
  /// boundary data or the system change.
  void update_boundary_terms(const PoreNetwork& net, const PressureBoundary& bc);
  /// The mixed solve's rows of A in the factor's elimination order (after factorizing).
  void build_elimination_rows(const PoreNetwork& net, const std::vector<double>& diag);
  /// residual_ = rhs_elim_ - A x (elimination order); returns the componentwise
  /// backward error of x.
  double backward_error(const std::vector<double>& x);

  SolvePrecision precision_;
  int last_corrections_ = 0;
  bool last_fell_back_ = false;
  double last_backward_error_ = 0;
  // The unknowns' system row by row in elimination order, for the mixed solve's
  // residuals: (A x)_k = diag_k x_k + sum coupling x_neighbour.
  std::vector<int> perm_;          ///< unknown at each elimination position
  std::vector<std::int32_t> slot_; ///< per cell: its elimination position, -1 when known
  std::vector<double> rhs_elim_;   ///< right-hand side in elimination order
  std::vector<double> diag_;
  std::vector<std::array<std::int32_t, 4>> neighbour_; ///< unknown, -1 for none
  std::vector<std::array<double, 4>> coupling_;
  std::vector<double> x_, residual_, correction_;

  CholeskyFactor factor_;
  std::vector<std::int32_t> row_; ///< per cell: its unknown's index, -1 when known
  std::vector<double> storage_;   ///< zeta per cell, with the floor of isolated cells
  std::array<bool, 2> dirichlet_{false, false};
  std::int64_t pinned_ = -1;
  std::vector<double> rhs_;
  std::vector<std::int32_t> cell_of_;  ///< per unknown: its cell
  std::vector<double> boundary_rhs_;   ///< per unknown
  std::vector<double> known_pressure_; ///< per cell (used where known)
  bool boundary_current_ = false;
  PressureBoundary boundary_of_terms_;
};

} // namespace gouge::pfv
