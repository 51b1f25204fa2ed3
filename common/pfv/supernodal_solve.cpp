#include "pfv/supernodal_solve.hpp"

#include "core/errors.hpp"
#include "core/parallel.hpp"
#include "pfv/blas.hpp"

#include <algorithm>
#include <cholmod.h>
#include <numeric>
#include <omp.h>

// BLAS (pfv/blas.hpp) takes the products with the larger supernodes' off-diagonal
// blocks. The triangular
// diagonal blocks are solved by the loops here: OpenBLAS's trsv takes a lock
// on its buffer pool at every call, and with two threads calling it side by
// side the waits made the 2-thread substitution a third slower.

namespace gouge::pfv {

namespace {

/// Below this many values a supernode's off-diagonal block is done by the
/// loops here: a BLAS call costs more than the arithmetic.
constexpr long kBlasMinValues = 256;

/// y = alpha op(A) x + beta y
void gemv(const char* trans, const int* m, const int* n, double alpha, const double* a,
          const int* lda, const double* x, double beta, double* y) {
  const int one = 1;
  dgemv_(trans, m, n, &alpha, a, lda, x, &one, &beta, y, &one);
}
void gemv(const char* trans, const int* m, const int* n, float alpha, const float* a,
          const int* lda, const float* x, float beta, float* y) {
  const int one = 1;
  sgemv_(trans, m, n, &alpha, a, lda, x, &one, &beta, y, &one);
}

/// b = b a^-1 for the lower-triangular n x n a (b is m x n).
void trsm_right_lower(int m, int n, const double* a, int lda, double* b, int ldb) {
  const double one = 1;
  dtrsm_("R", "L", "N", "N", &m, &n, &one, a, &lda, b, &ldb);
}
void trsm_right_lower(int m, int n, const float* a, int lda, float* b, int ldb) {
  const float one = 1;
  strsm_("R", "L", "N", "N", &m, &n, &one, a, &lda, b, &ldb);
}

template <typename T>
struct Supernodes {
  int count;
  const int* super; ///< first column of each supernode, count + 1
  const int* pi;    ///< first row index of each supernode in s, count + 1
  const int* px;    ///< first value of each supernode in x, count + 1
  const int* s;     ///< row indices, the supernode's own columns first
  const T* x;       ///< values, one dense column-major block per supernode
  /// Null: x is CHOLMOD's layout (an m x c column-major block per supernode, the upper
  /// triangle of its diagonal block stored too). Otherwise x is packed (see
  /// SupernodalSolve::setup_single) and supernode k starts at x + packed_start[k].
  const std::int64_t* packed_start = nullptr;
};

/// Where supernode k's values are: column j of its diagonal block at diagonal(j)[j .. c),
/// its rows below the diagonal block a (m - c) x c column-major block `below` of leading
/// dimension `ld`. CHOLMOD's layout stores the diagonal block's upper triangle as well
/// (a fifth of the values at the paper's size), which every sweep steps over column by
/// column; the packed layout leaves it out, so that a sweep reads one contiguous stream.
template <typename T>
struct BlockView {
  const T* diagonal_start;
  int c, m;
  bool packed;
  const T* below;
  int ld;
  const T* diagonal(int j) const {
    if (!packed) return diagonal_start + static_cast<std::ptrdiff_t>(j) * m;
    // Column j holds rows j .. c - 1, after the c - q values of each column q < j.
    const std::ptrdiff_t start =
        static_cast<std::ptrdiff_t>(j) * c - static_cast<std::ptrdiff_t>(j) * (j - 1) / 2;
    return diagonal_start + start - j;
  }
};

template <typename T>
BlockView<T> block_of(const Supernodes<T>& L, int k) {
  const int c = L.super[k + 1] - L.super[k], m = L.pi[k + 1] - L.pi[k];
  if (!L.packed_start) {
    const T* block = L.x + L.px[k];
    return {block, c, m, false, block + c, m};
  }
  const T* start = L.x + L.packed_start[k];
  return {start, c, m, true, start + static_cast<std::ptrdiff_t>(c) * (c + 1) / 2, m - c};
}

/// A supernodal factor: numeric (double), or symbolic only when its values are elsewhere
/// (the single-precision factorization's).
void check_supernodal(const cholmod_factor& f) {
  if (!f.is_super || (f.xtype != CHOLMOD_REAL && f.xtype != CHOLMOD_PATTERN) ||
      f.itype != CHOLMOD_INT)
    throw NumericalError("pfv: the pressure factor is not a real supernodal factor");
}

template <typename T>
Supernodes<T> supernodes_of(const cholmod_factor& f, const T* x) {
  check_supernodal(f);
  return {static_cast<int>(f.nsuper),    static_cast<const int*>(f.super),
          static_cast<const int*>(f.pi), static_cast<const int*>(f.px),
          static_cast<const int*>(f.s),  x};
}

/// y = L^-1 y for a supernode's dense lower-triangular diagonal block (column
/// major, leading dimension m), four columns per pass over the rows below them:
/// every element receives its updates one column at a time in column order, as a
/// column-by-column axpy would (the same bits), but the rows are read and written
/// once per four columns and four column streams are in flight at once.
template <typename T>
void diagonal_forward(const BlockView<T>& block, T* y) {
  const int c = block.c;
  int j = 0;
  for (; j + 4 <= c; j += 4) {
    const T* __restrict c0 = block.diagonal(j);
    const T* __restrict c1 = block.diagonal(j + 1);
    const T* __restrict c2 = block.diagonal(j + 2);
    const T* __restrict c3 = block.diagonal(j + 3);
    const T y0 = y[j] / c0[j];
    y[j] = y0;
    y[j + 1] -= c0[j + 1] * y0;
    y[j + 2] -= c0[j + 2] * y0;
    y[j + 3] -= c0[j + 3] * y0;
    const T y1 = y[j + 1] / c1[j + 1];
    y[j + 1] = y1;
    y[j + 2] -= c1[j + 2] * y1;
    y[j + 3] -= c1[j + 3] * y1;
    const T y2 = y[j + 2] / c2[j + 2];
    y[j + 2] = y2;
    y[j + 3] -= c2[j + 3] * y2;
    const T y3 = y[j + 3] / c3[j + 3];
    y[j + 3] = y3;
    T* __restrict rest = y;
    for (int i = j + 4; i < c; ++i)
      rest[i] = (((rest[i] - c0[i] * y0) - c1[i] * y1) - c2[i] * y2) - c3[i] * y3;
  }
  for (; j < c; ++j) {
    const T* __restrict col = block.diagonal(j);
    const T yj = y[j] / col[j];
    y[j] = yj;
    T* __restrict rest = y;
    for (int i = j + 1; i < c; ++i)
      rest[i] -= col[i] * yj;
  }
}

/// Four partial sums in a fixed pattern: the dot product runs at the adder's
/// throughput, not its latency, and sums the same way every time.
template <typename T>
T dot(const T* __restrict a, const T* __restrict b, int n) {
  T s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 += a[i] * b[i];
    s1 += a[i + 1] * b[i + 1];
    s2 += a[i + 2] * b[i + 2];
    s3 += a[i + 3] * b[i + 3];
  }
  for (; i < n; ++i)
    s0 += a[i] * b[i];
  return (s0 + s1) + (s2 + s3);
}

/// y = L^-T y for the diagonal block: column by column from the last, each a
/// dot product with the entries already solved.
template <typename T>
void diagonal_backward(const BlockView<T>& block, T* y) {
  for (int j = block.c - 1; j >= 0; --j) {
    const T* col = block.diagonal(j);
    y[j] = (y[j] - dot(col + j + 1, y + j + 1, block.c - j - 1)) / col[j];
  }
}

/// L y = y restricted to supernode k's columns, its updates of the rows below
/// summed in `work`; those of top rows go to `top_buffer` when given.
template <typename T>
void forward_supernode(const Supernodes<T>& L, int k, T* y, T* work, T* top_buffer,
                       const std::uint8_t* top_col) {
  const int k1 = L.super[k], c = L.super[k + 1] - k1;
  const int m = L.pi[k + 1] - L.pi[k], below = m - c;
  const BlockView<T> block = block_of(L, k);
  const int* rows = L.s + L.pi[k];
  diagonal_forward(block, y + k1);
  if (below == 0) return;
  if (static_cast<long>(below) * c >= kBlasMinValues) {
    gemv("N", &below, &c, T(1), block.below, &block.ld, y + k1, T(0), work);
  } else {
    // Column by column into each element, four columns per pass (as in diagonal_forward).
    std::fill(work, work + below, T(0));
    T* __restrict t = work;
    int j = 0;
    for (; j + 4 <= c; j += 4) {
      const T* __restrict c0 = block.below + static_cast<std::ptrdiff_t>(j) * block.ld;
      const T* __restrict c1 = c0 + block.ld;
      const T* __restrict c2 = c1 + block.ld;
      const T* __restrict c3 = c2 + block.ld;
      const T y0 = y[k1 + j], y1 = y[k1 + j + 1], y2 = y[k1 + j + 2], y3 = y[k1 + j + 3];
      for (int i = 0; i < below; ++i)
        t[i] = (((t[i] + c0[i] * y0) + c1[i] * y1) + c2[i] * y2) + c3[i] * y3;
    }
    for (; j < c; ++j) {
      const T* __restrict col = block.below + static_cast<std::ptrdiff_t>(j) * block.ld;
      const T yj = y[k1 + j];
      for (int i = 0; i < below; ++i)
        t[i] += col[i] * yj;
    }
  }
  for (int i = 0; i < below; ++i) {
    const int r = rows[c + i];
    if (top_buffer && top_col[r])
      top_buffer[r] += work[i];
    else
      y[r] -= work[i];
  }
}

/// L' x = y restricted to supernode k's columns, the rows below already final.
template <typename T>
void backward_supernode(const Supernodes<T>& L, int k, T* y, T* work) {
  const int k1 = L.super[k], c = L.super[k + 1] - k1;
  const int m = L.pi[k + 1] - L.pi[k], below = m - c;
  const BlockView<T> block = block_of(L, k);
  const int* rows = L.s + L.pi[k];
  if (below > 0) {
    for (int i = 0; i < below; ++i)
      work[i] = y[rows[c + i]];
    if (static_cast<long>(below) * c >= kBlasMinValues) {
      gemv("T", &below, &c, T(-1), block.below, &block.ld, work, T(1), y + k1);
    } else {
      for (int j = 0; j < c; ++j)
        y[k1 + j] -= dot(block.below + static_cast<std::ptrdiff_t>(j) * block.ld, work, below);
    }
  }
  diagonal_backward(block, y + k1);
}

/// The top's supernodes in the single-precision copy hold M = [L11^-1; L21 L11^-1]
/// instead of [L11; L21] (see SupernodalSolve::setup_single): the forward step of
/// supernode k is then one product [y_k; u] = M y_k, y_k <- y_k, y(rows below) -= u,
/// and the backward step x_k = M' [y_k; -x(rows below)] (L11^-T (y_k - L21' x_below)).
/// Each is split in two parts with disjoint outputs: rows r0 .. r1 of M forward, and
/// columns j0 .. j1 backward. The forward part reads y_k from y and writes y_k's new
/// values to `solved` (the rows below, in y, are other supernodes' columns); the
/// backward part reads y_k from `solved` and the rows below (its ancestors' x, solved
/// before it) from y, and writes x_k to y. No part writes what the other reads.
template <typename T>
void forward_inverse_part(const Supernodes<T>& L, int k, int r0, int r1, T* y, T* solved, T* out) {
  const int k1 = L.super[k], c = L.super[k + 1] - k1, m = L.pi[k + 1] - L.pi[k];
  const BlockView<T> block = block_of(L, k);
  const int* rows = L.s + L.pi[k];
  const int t1 = std::min(r1, c);
  if (r0 < t1) {
    std::fill(out + r0, out + t1, T(0));
    for (int j = 0; j < t1; ++j) {
      const T* __restrict col = block.diagonal(j);
      T* __restrict o = out;
      const T yj = y[k1 + j];
      for (int r = std::max(j, r0); r < t1; ++r)
        o[r] += col[r] * yj;
    }
    for (int r = r0; r < t1; ++r)
      solved[k1 + r] = out[r];
  }
  const int b0 = std::max(r0, c) - c, b1 = r1 - c;
  if (b1 <= b0) return;
  const int nb = b1 - b0;
  T* u = out + c + b0;
  if (static_cast<long>(nb) * c >= kBlasMinValues) {
    gemv("N", &nb, &c, T(1), block.below + b0, &block.ld, y + k1, T(0), u);
  } else {
    std::fill(u, u + nb, T(0));
    for (int j = 0; j < c; ++j) {
      const T* __restrict col = block.below + static_cast<std::ptrdiff_t>(j) * block.ld + b0;
      T* __restrict o = u;
      const T yj = y[k1 + j];
      for (int i = 0; i < nb; ++i)
        o[i] += col[i] * yj;
    }
  }
  for (int i = 0; i < nb; ++i)
    y[rows[c + b0 + i]] -= u[i];
  (void)m;
}

template <typename T>
void backward_inverse_part(const Supernodes<T>& L, int k, int j0, int j1, T* y, const T* solved,
                           T* v, T* out) {
  if (j1 <= j0) return;
  const int k1 = L.super[k], c = L.super[k + 1] - k1;
  const int m = L.pi[k + 1] - L.pi[k], below = m - c;
  const BlockView<T> block = block_of(L, k);
  const int* rows = L.s + L.pi[k];
  for (int i = j0; i < c; ++i)
    v[i] = solved[k1 + i];
  for (int i = c; i < m; ++i)
    v[i] = y[rows[i]];
  const int nj = j1 - j0;
  if (below > 0 && static_cast<long>(below) * nj >= kBlasMinValues) {
    gemv("T", &below, &nj, T(1), block.below + static_cast<std::ptrdiff_t>(j0) * block.ld,
         &block.ld, v + c, T(0), out + j0);
  } else {
    for (int j = j0; j < j1; ++j)
      out[j] = dot(block.below + static_cast<std::ptrdiff_t>(j) * block.ld, v + c, below);
  }
  for (int j = j0; j < j1; ++j)
    y[k1 + j] = dot(block.diagonal(j) + j, v + j, c - j) - out[j];
}

/// First index of the second part when items of the given costs are cut in two halves
/// of about equal cost (the first part the smaller when no cut is exact).
template <typename F>
int balanced_cut(int count, F&& cost) {
  double total = 0;
  for (int i = 0; i < count; ++i)
    total += cost(i);
  double sum = 0;
  for (int i = 0; i < count; ++i) {
    sum += cost(i);
    if (sum >= 0.5 * total) return i + 1;
  }
  return count;
}

} // namespace

void SupernodalSolve::setup(const cholmod_factor& factor) {
  const auto L = supernodes_of(factor, static_cast<const double*>(factor.x));
  n_ = static_cast<int>(factor.n);
  const int ns = L.count;
  std::vector<std::int32_t> column_owner(n_);
  for (int k = 0; k < ns; ++k)
    for (int q = L.super[k]; q < L.super[k + 1]; ++q)
      column_owner[q] = k;
  // The supernodal elimination tree: the parent holds the first row below the block.
  std::vector<std::int32_t> parent(ns, -1);
  std::vector<double> work(ns), subtree(ns);
  std::size_t widest = 0;
  // The packed layout's offsets (see setup_single): the values each supernode's sweeps read.
  packed_start_.assign(static_cast<std::size_t>(ns) + 1, 0);
  for (int k = 0; k < ns; ++k) {
    const int c = L.super[k + 1] - L.super[k], m = L.pi[k + 1] - L.pi[k];
    if (m > c) parent[k] = column_owner[L.s[L.pi[k] + c]];
    work[k] = static_cast<double>(m) * c;
    packed_start_[k + 1] = packed_start_[k] + static_cast<std::int64_t>(c) * (c + 1) / 2 +
                           static_cast<std::int64_t>(m - c) * c;
    widest = std::max<std::size_t>(widest, static_cast<std::size_t>(m - c));
  }
  subtree = work;
  for (int k = 0; k < ns; ++k) // children come before their parent
    if (parent[k] >= 0) subtree[parent[k]] += subtree[k];
  std::vector<std::int32_t> child_start(ns + 1, 0), children(ns);
  for (int k = 0; k < ns; ++k)
    if (parent[k] >= 0) ++child_start[parent[k] + 1];
  std::partial_sum(child_start.begin(), child_start.end(), child_start.begin());
  {
    std::vector<std::int32_t> fill(child_start.begin(), child_start.end() - 1);
    for (int k = 0; k < ns; ++k)
      if (parent[k] >= 0) children[fill[parent[k]]++] = k;
  }

  // Descend from the roots, always opening the largest subtree, and keep the
  // frontier whose two-bin split (largest first into the lighter bin) makes
  // the longest path, max(bin) + top, shortest.
  std::vector<std::int32_t> frontier;
  double total = 0;
  for (int k = 0; k < ns; ++k)
    if (parent[k] < 0) {
      frontier.push_back(k);
      total += subtree[k];
    }
  double top = 0, best_cost = total;
  std::vector<std::int32_t> best_frontier = frontier;
  std::vector<std::uint8_t> best_bin(frontier.size(), 0);
  const auto by_size = [&](std::int32_t a, std::int32_t b) {
    return subtree[a] != subtree[b] ? subtree[a] > subtree[b] : a < b;
  };
  for (int round = 0; round < 256 && !frontier.empty(); ++round) {
    std::sort(frontier.begin(), frontier.end(), by_size);
    double load[2] = {0, 0};
    std::vector<std::uint8_t> bin(frontier.size());
    for (std::size_t q = 0; q < frontier.size(); ++q) {
      bin[q] = load[1] < load[0] ? 1 : 0;
      load[bin[q]] += subtree[frontier[q]];
    }
    const double cost = std::max(load[0], load[1]) + top;
    if (cost < best_cost) {
      best_cost = cost;
      best_frontier = frontier;
      best_bin = bin;
    }
    const std::int32_t open = frontier.front();
    if (child_start[open] == child_start[open + 1]) break; // a leaf: nothing left to split
    frontier.erase(frontier.begin());
    top += work[open];
    for (int q = child_start[open]; q < child_start[open + 1]; ++q)
      frontier.push_back(children[q]);
  }

  std::vector<std::uint8_t> part(ns, 2);
  std::vector<std::uint8_t> is_frontier(ns, 0);
  for (std::size_t q = 0; q < best_frontier.size(); ++q) {
    part[best_frontier[q]] = best_bin[q];
    is_frontier[best_frontier[q]] = 1;
  }
  for (int k = ns - 1; k >= 0; --k) // parents first: a subtree takes its root's set
    if (!is_frontier[k] && parent[k] >= 0 && part[parent[k]] != 2) part[k] = part[parent[k]];
  for (auto& s : set_)
    s.clear();
  for (int k = 0; k < ns; ++k)
    set_[part[k]].push_back(k);
  top_col_.assign(n_, 0);
  double top_values = 0;
  for (std::int32_t k : set_[2]) {
    top_values += work[k];
    for (int q = L.super[k]; q < L.super[k + 1]; ++q)
      top_col_[q] = 1;
  }
  top_share_ = total > 0 ? top_values / total : 0.0;
  widest_ = std::max<std::size_t>(widest, 1);
  // The top's steps for the two-part sweep of the single-precision copy: a large
  // supernode alone, split in two; a run of small ones (below kTopSplitValues), on part 0.
  top_steps_.clear();
  tallest_ = 1;
  for (std::size_t q = 0; q < set_[2].size(); ++q) {
    const int k = set_[2][q];
    const int c = L.super[k + 1] - L.super[k], m = L.pi[k + 1] - L.pi[k];
    tallest_ = std::max<std::size_t>(tallest_, static_cast<std::size_t>(m));
    const double values = 0.5 * c * (c + 1.0) + static_cast<double>(m - c) * c;
    if (values >= kTopSplitValues) {
      const int rows = balanced_cut(m, [c](int r) { return r < c ? r + 1.0 : double(c); });
      const int columns = balanced_cut(c, [c, m](int j) { return double(c - j) + (m - c); });
      top_steps_.push_back({static_cast<int>(q), static_cast<int>(q) + 1, rows, columns});
    } else if (!top_steps_.empty() && top_steps_.back().row_cut < 0) {
      top_steps_.back().last = static_cast<int>(q) + 1;
    } else {
      top_steps_.push_back({static_cast<int>(q), static_cast<int>(q) + 1, -1, -1});
    }
  }
  double_.resize(n_, widest_, 0);
  release_single();
}

void SupernodalSolve::release_single() {
  decltype(single_values_)().swap(single_values_);
  single_ = Workspace<float>();
}

template <typename T>
void SupernodalSolve::Workspace<T>::resize(int n, std::size_t widest, std::size_t tallest) {
  y.assign(n, T(0));
  solved.assign(tallest > 0 ? n : 0, T(0));
  for (int b = 0; b < 2; ++b) {
    buffer[b].assign(n, T(0));
    work[b].assign(widest, T(0));
    gathered[b].assign(tallest, T(0));
    product[b].assign(tallest, T(0));
  }
}

void SupernodalSolve::setup_single(const cholmod_factor& factor) {
  if (factor.xtype != CHOLMOD_REAL || !factor.x)
    throw NumericalError("pfv: single-precision copy of a factor without values");
  pack_single(factor, static_cast<const double*>(factor.x));
}

void SupernodalSolve::setup_single(const cholmod_factor& factor, const float* values) {
  pack_single(factor, values);
}

template <typename T>
void SupernodalSolve::pack_single(const cholmod_factor& factor, const T* values) {
  check_setup(factor);
  const auto L = supernodes_of(factor, values);
  // Packed: per supernode, the lower triangle of its diagonal block column by column
  // (column j from row j), then its rows below as an (m - c) x c column-major block,
  // at the offsets setup() made.
  single_values_.resize(static_cast<std::size_t>(packed_start_.back()));
  const Supernodes<float> packed{
      L.count, L.super, L.pi, L.px, L.s, single_values_.data(), packed_start_.data()};
  // The top's supernodes as M = [L11^-1; L21 L11^-1] (see forward_inverse_part), made in
  // T from a copy of the block: B L11^-1 for B = [I; L21].
  std::vector<std::int64_t> top_start(set_[2].size() + 1, 0);
  for (std::size_t q = 0; q < set_[2].size(); ++q) {
    const int k = set_[2][q];
    top_start[q + 1] = top_start[q] + static_cast<std::int64_t>(L.pi[k + 1] - L.pi[k]) *
                                          (L.super[k + 1] - L.super[k]);
  }
  std::vector<T> inverse(static_cast<std::size_t>(top_start.back()));
  const int team = n_ >= min_parallel_items() && omp_get_max_threads() >= 2 ? 2 : 1;
  std::vector<std::int32_t> inverse_of(L.count, -1);
  for (std::size_t q = 0; q < set_[2].size(); ++q) {
    const int k = set_[2][q];
    const int c = L.super[k + 1] - L.super[k], m = L.pi[k + 1] - L.pi[k];
    const T* block = values + L.px[k];
    T* into = inverse.data() + top_start[q];
    std::vector<T> diagonal(static_cast<std::size_t>(c) * c, T(0));
    for (int j = 0; j < c; ++j) {
      for (int i = j; i < c; ++i)
        diagonal[static_cast<std::size_t>(j) * c + i] =
            block[static_cast<std::ptrdiff_t>(j) * m + i];
      for (int i = 0; i < m; ++i)
        into[static_cast<std::ptrdiff_t>(j) * m + i] =
            i < c ? T(i == j ? 1 : 0) : block[static_cast<std::ptrdiff_t>(j) * m + i];
    }
    // Rows are independent: two fixed halves, side by side when two threads are free.
#pragma omp parallel for schedule(static, 1) num_threads(team) if (team > 1)
    for (int part = 0; part < 2; ++part) {
      const int r0 = m * part / 2, rows = m * (part + 1) / 2 - r0;
      if (rows > 0) trsm_right_lower(rows, c, diagonal.data(), c, into + r0, m);
    }
    inverse_of[k] = static_cast<std::int32_t>(q);
  }
#pragma omp parallel for schedule(dynamic, 64) if (n_ >= min_parallel_items())
  for (int k = 0; k < L.count; ++k) {
    BlockView<T> from = block_of(L, k);
    if (inverse_of[k] >= 0) { // M, in CHOLMOD's layout
      const T* block = inverse.data() + top_start[inverse_of[k]];
      from = {block, from.c, from.m, false, block + from.c, from.m};
    }
    const BlockView<float> to = block_of(packed, k);
    for (int j = 0; j < from.c; ++j) {
      const T* a = from.diagonal(j);
      float* b = const_cast<float*>(to.diagonal(j));
      for (int i = j; i < from.c; ++i)
        b[i] = static_cast<float>(a[i]);
      const T* below = from.below + static_cast<std::ptrdiff_t>(j) * from.ld;
      float* into = const_cast<float*>(to.below) + static_cast<std::ptrdiff_t>(j) * to.ld;
      for (int i = 0; i < from.m - from.c; ++i)
        into[i] = static_cast<float>(below[i]);
    }
  }
  single_.resize(n_, widest_, tallest_);
}

template <typename T>
void SupernodalSolve::sweep(const cholmod_factor& factor, const T* values,
                            const std::int64_t* packed_start, Workspace<T>& w) const {
  auto L = supernodes_of(factor, values);
  L.packed_start = packed_start;
  T* y = w.y.data();
  for (std::int32_t k : set_[2])
    for (int q = L.super[k]; q < L.super[k + 1]; ++q)
      w.buffer[0][q] = w.buffer[1][q] = T(0);

  const int team = n_ >= min_parallel_items() && omp_get_max_threads() >= 2 ? 2 : 1;
  // Forward: the two sets (side by side), then the top with their buffered updates.
#pragma omp parallel for schedule(static, 1) num_threads(team)
  for (int s = 0; s < 2; ++s)
    for (std::int32_t k : set_[s])
      forward_supernode(L, k, y, w.work[s].data(), w.buffer[s].data(), top_col_.data());
  for (std::int32_t k : set_[2])
    for (int q = L.super[k]; q < L.super[k + 1]; ++q)
      y[q] = (y[q] - w.buffer[0][q]) - w.buffer[1][q];
  if (packed_start) {
    sweep_top_by_inverses(factor, values, packed_start, team, w);
  } else {
    for (std::int32_t k : set_[2])
      forward_supernode(L, k, y, w.work[0].data(), static_cast<T*>(nullptr), nullptr);
    // Backward: the top, then the two sets (side by side), each from its roots down.
    for (auto it = set_[2].rbegin(); it != set_[2].rend(); ++it)
      backward_supernode(L, *it, y, w.work[0].data());
  }
#pragma omp parallel for schedule(static, 1) num_threads(team)
  for (int s = 0; s < 2; ++s)
    for (auto it = set_[s].rbegin(); it != set_[s].rend(); ++it)
      backward_supernode(L, *it, y, w.work[s].data());
}

template <typename T>
void SupernodalSolve::sweep_top_by_inverses(const cholmod_factor& factor, const T* values,
                                            const std::int64_t* packed_start, int team,
                                            Workspace<T>& w) const {
  auto L = supernodes_of(factor, values);
  L.packed_start = packed_start;
  T* y = w.y.data();
  T* solved = w.solved.data();
  const auto& top = set_[2];
  // Forward, then backward, one step at a time: both parts of a step, then a barrier.
  // Part p runs on thread p of two, or both on one thread: the same operations.
#pragma omp parallel num_threads(team)
  {
    const int me = omp_get_thread_num(), threads = omp_get_num_threads();
    for (const TopStep& step : top_steps_) {
      for (int part = me; part < 2; part += threads) {
        T* out = w.product[part].data();
        if (step.row_cut < 0) {
          if (part == 0)
            for (int q = step.first; q < step.last; ++q) {
              const int k = top[q];
              forward_inverse_part(L, k, 0, L.pi[k + 1] - L.pi[k], y, solved, out);
            }
        } else {
          const int k = top[step.first];
          const int m = L.pi[k + 1] - L.pi[k];
          forward_inverse_part(L, k, part == 0 ? 0 : step.row_cut, part == 0 ? step.row_cut : m, y,
                               solved, out);
        }
      }
#pragma omp barrier
    }
    for (auto it = top_steps_.rbegin(); it != top_steps_.rend(); ++it) {
      const TopStep& step = *it;
      for (int part = me; part < 2; part += threads) {
        T* v = w.gathered[part].data();
        T* out = w.product[part].data();
        if (step.row_cut < 0) {
          if (part == 0)
            for (int q = step.last - 1; q >= step.first; --q) {
              const int k = top[q];
              backward_inverse_part(L, k, 0, L.super[k + 1] - L.super[k], y, solved, v, out);
            }
        } else {
          const int k = top[step.first];
          const int c = L.super[k + 1] - L.super[k];
          backward_inverse_part(L, k, part == 0 ? 0 : step.column_cut,
                                part == 0 ? step.column_cut : c, y, solved, v, out);
        }
      }
      if (it + 1 != top_steps_.rend()) { // the region's end is the last one's barrier
#pragma omp barrier
      }
    }
  }
}

void SupernodalSolve::check_setup(const cholmod_factor& factor) const {
  if (static_cast<int>(factor.n) != n_ || static_cast<int>(top_col_.size()) != n_)
    throw NumericalError("pfv: supernodal solve used before its setup");
}

void SupernodalSolve::solve(const cholmod_factor& factor, const double* b, double* x) {
  check_setup(factor);
  const int* perm = static_cast<const int*>(factor.Perm);
  double* y = double_.y.data();
  for (int k = 0; k < n_; ++k)
    y[k] = b[perm ? perm[k] : k];
  sweep(factor, static_cast<const double*>(factor.x), nullptr, double_);
  for (int k = 0; k < n_; ++k)
    x[perm ? perm[k] : k] = y[k];
}

void SupernodalSolve::solve_single(const cholmod_factor& factor, const double* b, double* x) {
  single(factor, b, x, static_cast<const int*>(factor.Perm));
}

void SupernodalSolve::solve_single_permuted(const cholmod_factor& factor, const double* b,
                                            double* x) {
  single(factor, b, x, nullptr);
}

void SupernodalSolve::single(const cholmod_factor& factor, const double* b, double* x,
                             const int* perm) {
  check_setup(factor);
  if (single_values_.empty() ||
      static_cast<std::int64_t>(single_values_.size()) != packed_start_.back())
    throw NumericalError("pfv: single-precision solve used before its setup");
  float* y = single_.y.data();
  for (int k = 0; k < n_; ++k)
    y[k] = static_cast<float>(b[perm ? perm[k] : k]);
  sweep(factor, single_values_.data(), packed_start_.data(), single_);
  for (int k = 0; k < n_; ++k)
    x[perm ? perm[k] : k] = static_cast<double>(y[k]);
}

} // namespace gouge::pfv
