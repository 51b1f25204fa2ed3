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
// over contiguous columns: the sweep streams the factor once each way, which is
// what bounds its cost.
#pragma once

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
  /// Share of the factor's values in the serial top part (diagnostic).
  double top_share() const { return top_share_; }

private:
  int n_ = 0;
  std::vector<std::int32_t> set_[3];  ///< supernodes of subtree set 0, set 1 and the top, ascending
  std::vector<std::uint8_t> top_col_; ///< per column: 1 if its supernode is in the top
  std::vector<double> y_;             ///< permuted right-hand side and solution
  std::vector<double> buffer_[2];     ///< per set: its updates of top rows
  std::vector<double> work_[2];       ///< per set: one supernode's off-diagonal rows
  double top_share_ = 0;
};

} // namespace gouge::pfv
