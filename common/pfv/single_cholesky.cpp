#include "pfv/single_cholesky.hpp"

#include "core/errors.hpp"
#include "core/parallel.hpp"
#include "pfv/blas.hpp"

#include <algorithm>
#include <cholmod.h>
#include <cmath>
#include <omp.h>

namespace gouge::pfv {

namespace {

/// Below this many multiply-adds a block operation is done by the loops here: a BLAS
/// call costs more than the arithmetic (most of the 11,000 supernodes at the paper's size).
constexpr long kBlasMinFlops = 8192;
/// Columns per panel of the blocked diagonal factorization.
constexpr int kPanel = 64;

/// The lower-triangular Cholesky factor of the jb x jb block at a (leading dimension
/// lda) in place, column by column; returns -1 or the failing column.
int potrf_unblocked(int jb, float* a, int lda) {
  for (int j = 0; j < jb; ++j) {
    float* col = a + static_cast<std::ptrdiff_t>(j) * lda;
    const float d = col[j];
    if (!(d > 0.0f) || !std::isfinite(d)) return j;
    const float root = std::sqrt(d);
    col[j] = root;
    for (int i = j + 1; i < jb; ++i)
      col[i] /= root;
    for (int k = j + 1; k < jb; ++k) {
      float* target = a + static_cast<std::ptrdiff_t>(k) * lda;
      const float lk = col[k];
      for (int i = k; i < jb; ++i)
        target[i] -= col[i] * lk;
    }
  }
  return -1;
}

/// The c x c diagonal block's factor (lower triangle) in place: panels of kPanel columns,
/// each factorized by the loops, the rows below it solved (strsm) and the trailing
/// block updated (ssyrk). Returns -1 or the failing column.
int potrf_blocked(int c, float* a, int lda) {
  const float one = 1.0f, minus_one = -1.0f;
  for (int j0 = 0; j0 < c; j0 += kPanel) {
    const int jb = std::min(kPanel, c - j0);
    float* diagonal = a + j0 + static_cast<std::ptrdiff_t>(j0) * lda;
    const int failed = potrf_unblocked(jb, diagonal, lda);
    if (failed >= 0) return j0 + failed;
    const int rest = c - j0 - jb;
    if (rest == 0) break;
    float* panel = diagonal + jb;
    strsm_("R", "L", "T", "N", &rest, &jb, &one, diagonal, &lda, panel, &lda);
    ssyrk_("L", "N", &rest, &jb, &minus_one, panel, &lda, &one,
           panel + static_cast<std::ptrdiff_t>(jb) * lda, &lda);
  }
  return -1;
}

/// below = below L11^-T for the (m - c) x c rows under a factorized diagonal block, in
/// `parts` row ranges by BLAS (on up to `team` threads) when large.
void solve_below(int c, int below, float* block, int m, int parts, int team) {
  if (below == 0) return;
  if (static_cast<long>(below) * c * c < 2 * kBlasMinFlops) {
    for (int j = 0; j < c; ++j) {
      const float* lj = block + static_cast<std::ptrdiff_t>(j) * m;
      float* xj = block + c + static_cast<std::ptrdiff_t>(j) * m;
      for (int k = 0; k < j; ++k) {
        const float ljk = block[j + static_cast<std::ptrdiff_t>(k) * m];
        const float* xk = block + c + static_cast<std::ptrdiff_t>(k) * m;
        for (int i = 0; i < below; ++i)
          xj[i] -= xk[i] * ljk;
      }
      const float d = lj[j];
      for (int i = 0; i < below; ++i)
        xj[i] /= d;
    }
    return;
  }
  // Rows are independent: in `parts` fixed row ranges (on as many threads as `team`).
  const float one = 1.0f;
#pragma omp parallel for schedule(static, 1) num_threads(team) if (team > 1)
  for (int part = 0; part < parts; ++part) {
    const int r0 = below * part / parts, rows = below * (part + 1) / parts - r0;
    if (rows > 0) strsm_("R", "L", "T", "N", &rows, &c, &one, block, &m, block + c + r0, &m);
  }
}

/// One thread's scratch: an ancestor's update and its row map.
struct Scratch {
  std::vector<float> update;
  std::vector<int> local_row; ///< per column of the matrix: its row in the ancestor's block
};

struct Structure {
  const int* super;
  const int* pi;
  const int* px;
  const int* s;
  const int* owner; ///< per column: its supernode
};

/// Factorizes supernode k (its block assembled and updated by every descendant) and
/// subtracts its update of each ancestor from that ancestor's block, or, for the
/// ancestors where `redirect[t]` is set, from `buffer + redirect_offset[t]`.
/// `parts` > 1 (the top, outside the sets' parallel loop): the rows below and the
/// ancestors' updates by BLAS in that many fixed row ranges, on up to `team` threads.
int factor_supernode(const Structure& L, int k, float* values, Scratch& scratch,
                     const std::uint8_t* redirect, const std::int64_t* redirect_offset,
                     float* buffer, int parts = 1, int team = 1) {
  const int k1 = L.super[k], c = L.super[k + 1] - k1;
  const int m = L.pi[k + 1] - L.pi[k], below = m - c;
  float* block = values + L.px[k];
  const int failed = c <= kPanel ? potrf_unblocked(c, block, m) : potrf_blocked(c, block, m);
  if (failed >= 0) return k1 + failed;
  solve_below(c, below, block, m, parts, team);
  const int* rows = L.s + L.pi[k];
  for (int i = c; i < m;) {
    // The next ancestor t: rows i .. i_end of this block are columns of t; their
    // update is C = L(i .. m, :) L(i .. i_end, :)' (the lower part of it).
    const int t = L.owner[rows[i]];
    int i_end = i + 1;
    while (i_end < m && rows[i_end] < L.super[t + 1])
      ++i_end;
    const int nrow = m - i, ncol = i_end - i;
    auto& C = scratch.update;
    if (C.size() < static_cast<std::size_t>(nrow) * ncol)
      C.resize(static_cast<std::size_t>(nrow) * ncol);
    const float* Li = block + i;
    if (static_cast<long>(nrow) * ncol * c < kBlasMinFlops) {
      std::fill(C.begin(), C.begin() + static_cast<std::ptrdiff_t>(nrow) * ncol, 0.0f);
      for (int q = 0; q < c; ++q) {
        const float* col = Li + static_cast<std::ptrdiff_t>(q) * m;
        for (int j = 0; j < ncol; ++j) {
          const float lj = col[j];
          float* Cj = C.data() + static_cast<std::ptrdiff_t>(j) * nrow;
          for (int r = j; r < nrow; ++r)
            Cj[r] += col[r] * lj;
        }
      }
    } else {
      const float one = 1.0f, zero = 0.0f;
      ssyrk_("L", "N", &ncol, &c, &one, Li, &m, &zero, C.data(), &nrow);
      const int rest = nrow - ncol;
#pragma omp parallel for schedule(static, 1) num_threads(team) if (team > 1)
      for (int part = 0; part < parts; ++part) {
        const int r0 = rest * part / parts, rows = rest * (part + 1) / parts - r0;
        if (rows > 0)
          sgemm_("N", "T", &rows, &ncol, &c, &one, Li + ncol + r0, &m, Li, &m, &zero,
                 C.data() + ncol + r0, &nrow);
      }
    }
    // Subtract C from t's block: its row map first (this block's rows are a subset of t's).
    const int t1 = L.super[t], mt = L.pi[t + 1] - L.pi[t];
    const int* trows = L.s + L.pi[t];
    int* local = scratch.local_row.data();
    for (int r = 0; r < mt; ++r)
      local[trows[r]] = r;
    float* target = redirect && redirect[t] ? buffer + redirect_offset[t] : values + L.px[t];
    for (int j = 0; j < ncol; ++j) {
      float* tcol = target + static_cast<std::ptrdiff_t>(rows[i + j] - t1) * mt;
      const float* Cj = C.data() + static_cast<std::ptrdiff_t>(j) * nrow;
      for (int r = j; r < nrow; ++r)
        tcol[local[rows[i + r]]] -= Cj[r];
    }
    i = i_end;
  }
  return -1;
}

} // namespace

int factorize_single(const cholmod_factor& symbolic, const LowerCsc& a,
                     const std::array<const std::vector<std::int32_t>*, 3>& sets,
                     SingleValues& values) {
  if (!symbolic.is_super || symbolic.itype != CHOLMOD_INT || static_cast<int>(symbolic.n) != a.n)
    throw NumericalError("pfv: single-precision factorization without a supernodal analysis");
  const int n = a.n, ns = static_cast<int>(symbolic.nsuper);
  const int* perm = static_cast<const int*>(symbolic.Perm);
  std::vector<int> owner(n);
  Structure L{static_cast<const int*>(symbolic.super), static_cast<const int*>(symbolic.pi),
              static_cast<const int*>(symbolic.px), static_cast<const int*>(symbolic.s),
              owner.data()};
  for (int k = 0; k < ns; ++k)
    for (int q = L.super[k]; q < L.super[k + 1]; ++q)
      owner[q] = k;

  // P A P', lower triangle by column in elimination order.
  std::vector<int> position(n);
  for (int k = 0; k < n; ++k)
    position[perm ? perm[k] : k] = k;
  std::vector<int> start(n + 1, 0);
  for (int j = 0; j < n; ++j)
    for (int p = a.column_start[j]; p < a.column_start[j + 1]; ++p)
      ++start[std::min(position[a.row[p]], position[j]) + 1];
  for (int j = 0; j < n; ++j)
    start[j + 1] += start[j];
  std::vector<int> row(start[n]);
  std::vector<float> value(start[n]);
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int j = 0; j < n; ++j)
      for (int p = a.column_start[j]; p < a.column_start[j + 1]; ++p) {
        const int r = position[a.row[p]], q = position[j];
        const int at = fill[std::min(r, q)]++;
        row[at] = std::max(r, q);
        value[at] = static_cast<float>(a.value[p]);
      }
  }

  // Assemble: each supernode's block zeroed, then its columns of P A P'.
  values.assign(static_cast<std::size_t>(symbolic.xsize), 0.0f);
  std::vector<std::uint8_t> top(ns, 0);
  for (std::int32_t k : *sets[2])
    top[k] = 1;
  std::vector<std::int64_t> top_offset(ns, 0);
  std::int64_t top_values = 0;
  for (std::int32_t k : *sets[2]) {
    top_offset[k] = top_values;
    top_values += static_cast<std::int64_t>(L.pi[k + 1] - L.pi[k]) * (L.super[k + 1] - L.super[k]);
  }
  const int team = n >= min_parallel_items() && omp_get_max_threads() >= 2 ? 2 : 1;
  std::vector<Scratch> scratch(2);
  for (auto& s : scratch)
    s.local_row.assign(n, 0);
#pragma omp parallel for schedule(static, 1) num_threads(team)
  for (int part = 0; part < 2; ++part) {
    int* local = scratch[part].local_row.data();
    for (int k = part; k < ns; k += 2) {
      const int mk = L.pi[k + 1] - L.pi[k];
      const int* rows = L.s + L.pi[k];
      for (int r = 0; r < mk; ++r)
        local[rows[r]] = r;
      float* block = values.data() + L.px[k];
      for (int q = L.super[k]; q < L.super[k + 1]; ++q)
        for (int p = start[q]; p < start[q + 1]; ++p)
          block[static_cast<std::ptrdiff_t>(q - L.super[k]) * mk + local[row[p]]] = value[p];
    }
  }

  // The two sets side by side (set 1's updates of the top into its own buffer), then the top.
  SingleValues buffer(static_cast<std::size_t>(top_values), 0.0f);
  int failed[2] = {-1, -1};
#pragma omp parallel for schedule(static, 1) num_threads(team)
  for (int set = 0; set < 2; ++set)
    for (std::int32_t k : *sets[set]) {
      failed[set] =
          factor_supernode(L, k, values.data(), scratch[set], set == 1 ? top.data() : nullptr,
                           top_offset.data(), buffer.data());
      if (failed[set] >= 0) break;
    }
  if (failed[0] >= 0 || failed[1] >= 0)
    return failed[0] < 0 ? failed[1] : failed[1] < 0 ? failed[0] : std::min(failed[0], failed[1]);
  for (std::int32_t k : *sets[2]) {
    float* block = values.data() + L.px[k];
    const float* update = buffer.data() + top_offset[k];
    const std::int64_t size =
        static_cast<std::int64_t>(L.pi[k + 1] - L.pi[k]) * (L.super[k + 1] - L.super[k]);
    for (std::int64_t v = 0; v < size; ++v)
      block[v] += update[v];
  }
  decltype(buffer)().swap(buffer);
  for (std::int32_t k : *sets[2]) {
    const int f =
        factor_supernode(L, k, values.data(), scratch[0], nullptr, nullptr, nullptr, 2, team);
    if (f >= 0) return f;
  }
  return -1;
}

} // namespace gouge::pfv
