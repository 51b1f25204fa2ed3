// Supernodal Cholesky factorization P A P' = L L' in single precision on
// CHOLMOD's symbolic supernodal analysis (its supernodes, row structure and
// value offsets), which SuiteSparse 5.12 only factorizes in double. Right-looking
// by supernode: assemble A's columns into each block, factor the diagonal block
// (blocked, BLAS-3), solve the rows below it (strsm), and subtract its update of
// each ancestor, one ancestor's columns at a time (sgemm). 83% of the flops are
// in these dense blocks, which float32 runs at twice double's rate and in half
// the memory.
//
// The two subtree sets of SupernodalSolve are factorized side by side: set 0
// subtracts its updates of the top separators from their blocks, set 1 into a
// buffer of its own that is added after both; the top follows on one thread. The
// operations and their order do not depend on the thread count, so the factor is
// bit-identical on one thread and two.
#pragma once

#include "core/large_blocks.hpp"
#include "pfv/lower_csc.hpp"

#include <array>
#include <cstdint>
#include <vector>

struct cholmod_factor_struct;

namespace gouge::pfv {

using SingleValues = std::vector<float, LargeBlockAllocator<float>>;

/// Factorizes A (original order, lower triangle) with the supernodal structure and
/// permutation of `symbolic` into `values` (CHOLMOD's layout: supernode k's m x c
/// column-major block from px[k], the diagonal block's upper triangle unused).
/// `sets`: supernodes of subtree set 0, set 1 and the top (SupernodalSolve::set()).
/// Returns -1, or the elimination position of a column whose pivot was not
/// positive (or not finite) in single precision: A is then not numerically
/// definite at float's precision and `values` is not a factor.
int factorize_single(const cholmod_factor_struct& symbolic, const LowerCsc& a,
                     const std::array<const std::vector<std::int32_t>*, 3>& sets,
                     SingleValues& values);

} // namespace gouge::pfv
