// Forward and backward substitution x = A^-1 b with a CHOLMOD supernodal
// factor P A P' = L L', on two cores at once.
//
// The supernodes' elimination tree is cut into two sets of disjoint subtrees of
// about equal size (the two halves of METIS's nested dissection) and the "top"
// above them (the separators). The forward sweep runs the two sets side by
// side, each keeping its updates of top rows in its own buffer, then the top;
// the backward sweep runs the top, then the two sets side by side (each reads
// only its ancestors, which are its own or the top's). Every floating-point
// operation is the same whether one thread or two run the sets, so the result
// does not depend on the thread count. Within a supernode the dense kernels run
// over contiguous columns, streaming the factor once each way; with 11,000 small
// supernodes at the paper's size the per-supernode work, not the memory
// bandwidth, bounds the cost (the loops here, BLAS only for large blocks). A
// single-precision copy of the values halves what is streamed: the mixed
// solve's corrections (PressureSolver). In that copy the top's supernodes hold
// [L11^-1; L21 L11^-1], so that each of their steps is one matrix-vector product,
// cut in two fixed parts that the two threads run side by side (issue 26: the top
// is 23-37% of the values, and solved by L11 it ran on one thread).
#pragma once

#include "core/large_blocks.hpp"

#include <cstdint>
#include <vector>

struct cholmod_factor_struct;

namespace gouge::pfv {

class SupernodalSolve {
public:
  /// Reads the factor's supernodal structure and splits its tree (after every
  /// analysis; cheap next to the factorization).
  void setup(const cholmod_factor_struct& factor);
  /// x = A^-1 b for the factor given to setup() (b and x of size n; may alias).
  void solve(const cholmod_factor_struct& factor, const double* b, double* x);
  /// Keeps a single-precision copy of the factor's values (after setup()), without the
  /// upper triangles of the diagonal blocks that CHOLMOD stores (a fifth of its values
  /// at the paper's size): every sweep then reads one contiguous stream.
  void setup_single(const cholmod_factor_struct& factor);
  /// The same from single-precision values in CHOLMOD's layout (the factorization of
  /// single_cholesky.hpp on the factor's symbolic analysis).
  void setup_single(const cholmod_factor_struct& factor, const float* values);
  /// Frees the single-precision copy (before a new factorization: it would be
  /// stale, and the factorization's peak memory need not hold it too).
  void release_single();
  /// x ~ A^-1 b by the single-precision copy, with single-precision sums: half
  /// the memory traffic of solve() for about 7 significant digits (a
  /// correction in iterative refinement, not a solution by itself).
  void solve_single(const cholmod_factor_struct& factor, const double* b, double* x);
  /// The same with b and x in the factor's elimination order (no permutation).
  void solve_single_permuted(const cholmod_factor_struct& factor, const double* b, double* x);
  /// Supernodes of subtree set 0, set 1 (s = 0, 1) and the top (s = 2), ascending.
  const std::vector<std::int32_t>& set(int s) const { return set_[s]; }
  /// Top supernodes the single-precision sweeps split over two parts (diagnostic).
  std::size_t top_split_supernodes() const {
    std::size_t count = 0;
    for (const TopStep& step : top_steps_)
      count += step.row_cut >= 0 ? 1 : 0;
    return count;
  }
  /// Share of the factor's values in the top part (diagnostic).
  double top_share() const { return top_share_; }
  /// Values a sweep reads: the factor's less the upper triangles of its diagonal blocks,
  /// the size of the packed single-precision copy (diagnostic).
  double values_read() const {
    return packed_start_.empty() ? 0.0 : static_cast<double>(packed_start_.back());
  }
  /// Number of supernodes of the factor (diagnostic).
  std::size_t supernodes() const { return set_[0].size() + set_[1].size() + set_[2].size(); }

private:
  template <typename T>
  struct Workspace {
    std::vector<T> y;           ///< permuted right-hand side and solution
    std::vector<T> buffer[2];   ///< per set: its updates of top rows
    std::vector<T> work[2];     ///< per set: one supernode's off-diagonal rows
    std::vector<T> solved;      ///< the top's solved values (sweep_top_by_inverses)
    std::vector<T> gathered[2]; ///< per part: a top supernode's right-hand side
    std::vector<T> product[2];  ///< per part: a top supernode's product
    void resize(int n, std::size_t widest, std::size_t tallest);
  };
  /// A step of the top's two-part sweep: supernodes set_[2][first .. last), one split
  /// in two parts at row row_cut (forward) and column column_cut (backward), or (cuts
  /// -1) a run of small ones on part 0.
  struct TopStep {
    int first, last, row_cut, column_cut;
  };
  /// A top supernode below this many values runs on part 0 alone (a barrier costs more
  /// than splitting it saves).
  static constexpr double kTopSplitValues = 32768;
  /// Forward and backward sweeps on w.y with the factor's structure and `values`.
  /// packed_start: null for CHOLMOD's layout of `values`, else the packed layout's offsets.
  template <typename T>
  void sweep(const cholmod_factor_struct& factor, const T* values, const std::int64_t* packed_start,
             Workspace<T>& w) const;
  /// The top of the single-precision copy's sweeps, forward and backward, in two parts
  /// per step (on two threads, or one: the same bits).
  template <typename T>
  void sweep_top_by_inverses(const cholmod_factor_struct& factor, const T* values,
                             const std::int64_t* packed_start, int team, Workspace<T>& w) const;
  void check_setup(const cholmod_factor_struct& factor) const;
  template <typename T>
  void pack_single(const cholmod_factor_struct& factor, const T* values);
  /// The single-precision substitution; b and x in elimination order when perm is null.
  void single(const cholmod_factor_struct& factor, const double* b, double* x, const int* perm);

  int n_ = 0;
  std::size_t widest_ = 1;
  std::size_t tallest_ = 1; ///< rows of the tallest top supernode
  std::vector<TopStep> top_steps_;
  std::vector<std::int32_t> set_[3];  ///< supernodes of subtree set 0, set 1 and the top, ascending
  std::vector<std::uint8_t> top_col_; ///< per column: 1 if its supernode is in the top
  Workspace<double> double_;
  Workspace<float> single_;
  /// The factor's values in single precision (tens of MB, made anew at each remesh),
  /// packed: each supernode's diagonal block without its upper triangle, then its rows
  /// below; supernode k starts at packed_start_[k] (set by setup(), from the structure).
  std::vector<float, LargeBlockAllocator<float>> single_values_;
  std::vector<std::int64_t> packed_start_;
  double top_share_ = 0;
};

} // namespace gouge::pfv
