#include "pfv/pressure_solver.hpp"

#include "core/errors.hpp"
#include "core/parallel.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace gouge::pfv {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
} // namespace

double throat_pressure_jump(const PoreNetwork& net, std::size_t t, const Vec3& g) {
  const auto& s = net.throat_shift[t];
  return g.x() * s[0] * net.frame.cell_size.x() + g.z() * s[1] * net.frame.cell_size.z();
}

double PressureSolver::known_value(const PoreNetwork& net, std::size_t c,
                                   const PressureBoundary& bc) const {
  if (static_cast<std::int64_t>(c) == pinned_) return 0.0;
  for (int k = 0; k < 2; ++k)
    if (dirichlet_[k] && net.touches_plate(c, k)) return bc.plate_pressure[k];
  return 0.0;
}

void PressureSolver::prepare(const PoreNetwork& net, std::span<const double> storage,
                             const std::array<bool, 2>& plate_dirichlet, std::int64_t pinned_cell,
                             double* assembly_seconds, double* analysis_seconds,
                             double* factorization_seconds, std::span<const double> order) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t nc = net.cell_count();
  dirichlet_ = plate_dirichlet;
  pinned_ = pinned_cell;
  storage_.assign(storage.begin(), storage.end());
  row_.assign(nc, -1);
  int n = 0;
  for (std::size_t c = 0; c < nc; ++c) {
    bool known = static_cast<std::int64_t>(c) == pinned_cell;
    for (int k = 0; k < 2; ++k)
      known = known || (dirichlet_[k] && net.touches_plate(c, k));
    if (!known) row_[c] = n++;
  }
  if (n == 0) throw NumericalError("pfv: every pore cell has an imposed pressure");

  // Diagonal and off-diagonal entries, column by column (column = unknown of cell c).
  cell_of_.assign(n, 0);
  for (std::size_t c = 0; c < nc; ++c)
    if (row_[c] >= 0) cell_of_[row_[c]] = static_cast<std::int32_t>(c);
  const std::vector<std::int32_t>& cell_of = cell_of_;
  boundary_current_ = false;
  std::vector<double> diag(n, 0.0);
  double diag_sum = 0;
  for (int j = 0; j < n; ++j) {
    const std::size_t c = cell_of[j];
    double d = storage_[c];
    for (int f = 0; f < 4; ++f) {
      const std::int32_t e = net.cell_throat[c][f];
      const auto t = static_cast<std::size_t>(e / 2);
      if (net.throat_cells[t][0] != net.throat_cells[t][1]) d += net.conductance[t];
    }
    diag[j] = d;
    diag_sum += d;
  }
  // A cell cut off from every other (all its throats closed, no storage) would
  // make the matrix singular; a diagonal 1e-12 of the mean keeps it definite
  // and leaves its pressure at its old value.
  const double floor = 1e-12 * diag_sum / n;
  for (int j = 0; j < n; ++j)
    if (diag[j] < floor) {
      storage_[cell_of[j]] += floor - diag[j];
      diag[j] = floor;
    }

  LowerCsc a;
  a.n = n;
  a.column_start.assign(n + 1, 0);
  a.row.reserve(static_cast<std::size_t>(n) * 3);
  a.value.reserve(static_cast<std::size_t>(n) * 3);
  std::array<std::pair<int, double>, 5> entries;
  for (int j = 0; j < n; ++j) {
    const std::size_t c = cell_of[j];
    int m = 0;
    entries[m++] = {j, diag[j]};
    for (int f = 0; f < 4; ++f) {
      const auto t = static_cast<std::size_t>(net.cell_throat[c][f] / 2);
      const std::size_t other = net.cell_across(c, f);
      if (other == c || row_[other] < 0 || row_[other] < j) continue;
      entries[m++] = {row_[other], -net.conductance[t]};
    }
    for (int q = 1; q < m; ++q) // insertion sort of at most 5 entries
      for (int u = q; u > 0 && entries[u].first < entries[u - 1].first; --u)
        std::swap(entries[u], entries[u - 1]);
    for (int q = 0; q < m; ++q) {
      if (q > 0 && entries[q].first == entries[q - 1].first) {
        a.value.back() += entries[q].second; // two throats to the same cell (small periods)
      } else {
        a.row.push_back(entries[q].first);
        a.value.push_back(entries[q].second);
      }
    }
    a.column_start[j + 1] = static_cast<int>(a.row.size());
  }
  std::vector<int> given;
  if (!order.empty()) {
    bool complete = true;
    for (int j = 0; j < n && complete; ++j)
      complete = std::isfinite(order[cell_of[j]]);
    if (complete) {
      given.resize(n);
      for (int j = 0; j < n; ++j)
        given[j] = j;
      std::stable_sort(given.begin(), given.end(),
                       [&](int x, int y) { return order[cell_of[x]] < order[cell_of[y]]; });
    }
  }
  if (assembly_seconds) *assembly_seconds += seconds_since(t0);
  factor_.keep_single_precision(precision_.mixed);
  factor_.set_single_factorization(precision_.mixed && precision_.single_factorization);
  factor_.factorize(a, analysis_seconds, factorization_seconds, given.empty() ? nullptr : &given);

  if (precision_.mixed) build_elimination_rows(net, diag);
}

void PressureSolver::build_elimination_rows(const PoreNetwork& net,
                                            const std::vector<double>& diag) {
  // The mixed solve works in the factor's elimination order, which keeps a row's
  // neighbours close in memory (nested dissection) and needs no permutation
  // around each single-precision substitution.
  perm_ = factor_.ordering();
  const auto n = static_cast<int>(perm_.size());
  std::vector<std::int32_t> position(n);
  for (int k = 0; k < n; ++k)
    position[perm_[k]] = k;
  slot_.assign(row_.size(), -1);
  for (std::size_t c = 0; c < row_.size(); ++c)
    if (row_[c] >= 0) slot_[c] = position[row_[c]];
  diag_.resize(n);
  neighbour_.assign(n, {-1, -1, -1, -1});
  coupling_.assign(n, {0, 0, 0, 0});
  for (int k = 0; k < n; ++k) {
    const int j = perm_[k];
    const std::size_t c = cell_of_[j];
    diag_[k] = diag[j];
    for (int f = 0; f < 4; ++f) {
      const auto t = static_cast<std::size_t>(net.cell_throat[c][f] / 2);
      const std::size_t other = net.cell_across(c, f);
      if (other == c || row_[other] < 0) continue;
      neighbour_[k][f] = slot_[other];
      coupling_[k][f] = -net.conductance[t];
    }
  }
}

std::vector<double> PressureSolver::elimination_order() const {
  std::vector<double> rank(row_.size(), -1.0);
  const std::vector<int> perm = factor_.ordering();
  std::vector<double> position(perm.size());
  for (std::size_t k = 0; k < perm.size(); ++k)
    position[perm[k]] = static_cast<double>(k);
  for (std::size_t c = 0; c < row_.size(); ++c)
    if (row_[c] >= 0) rank[c] = position[row_[c]];
  return rank;
}

void PressureSolver::update_boundary_terms(const PoreNetwork& net, const PressureBoundary& bc) {
  const auto n = static_cast<std::int64_t>(cell_of_.size());
  boundary_rhs_.assign(cell_of_.size(), 0.0);
#pragma omp parallel for schedule(static) if (n >= min_parallel_items())
  for (std::int64_t j = 0; j < n; ++j) {
    const std::size_t c = cell_of_[j];
    double b = 0;
    for (int f = 0; f < 4; ++f) {
      const std::int32_t e = net.cell_throat[c][f];
      const auto t = static_cast<std::size_t>(e / 2);
      const int side = e & 1;
      const auto other = static_cast<std::size_t>(net.throat_cells[t][1 - side]);
      const double k = net.conductance[t];
      // Flux out of c through t is k (P_c - P_other - jump) seen from a; the jump
      // changes sign seen from b.
      const double jump = throat_pressure_jump(net, t, bc.gradient);
      b += side == 0 ? k * jump : -k * jump;
      if (row_[other] < 0 && other != c) b += k * known_value(net, other, bc);
    }
    boundary_rhs_[j] = b;
  }
  known_pressure_.assign(row_.size(), 0.0);
  for (std::size_t c = 0; c < row_.size(); ++c)
    if (row_[c] < 0) known_pressure_[c] = known_value(net, c, bc);
  boundary_of_terms_ = bc;
  boundary_current_ = true;
}

void PressureSolver::solve(const PoreNetwork& net, std::span<const double> old_pressure,
                           std::span<const double> volume_rate, const PressureBoundary& bc,
                           std::span<double> pressure) {
  if (!prepared()) throw NumericalError("pfv: pressure solve before the system was prepared");
  if (!boundary_current_ || bc.plate_dirichlet != boundary_of_terms_.plate_dirichlet ||
      bc.plate_pressure != boundary_of_terms_.plate_pressure ||
      bc.gradient != boundary_of_terms_.gradient)
    update_boundary_terms(net, bc);
  const auto n = static_cast<std::int64_t>(cell_of_.size());
  const auto nc = static_cast<std::int64_t>(net.cell_count());
  auto rhs_of = [&](std::int64_t j) {
    const std::size_t c = cell_of_[j];
    return storage_[c] * old_pressure[c] - volume_rate[c] + boundary_rhs_[j];
  };
  rhs_.resize(cell_of_.size());
  last_corrections_ = 0;
  last_fell_back_ = false;
  if (!(precision_.mixed && factor_.keeps_single_precision())) {
#pragma omp parallel for schedule(static) if (n >= min_parallel_items())
    for (std::int64_t j = 0; j < n; ++j)
      rhs_[j] = rhs_of(j);
    factor_.solve(rhs_.data(), rhs_.data());
#pragma omp parallel for schedule(static) if (nc >= min_parallel_items())
    for (std::int64_t c = 0; c < nc; ++c)
      pressure[c] = row_[c] >= 0 ? rhs_[row_[c]] : known_pressure_[c];
    return;
  }
  // In elimination order (see build_elimination_rows): b, x, residual and correction.
  x_.resize(cell_of_.size());
  rhs_elim_.resize(cell_of_.size());
#pragma omp parallel for schedule(static) if (n >= min_parallel_items())
  for (std::int64_t k = 0; k < n; ++k) {
    const int j = perm_[k];
    x_[k] = old_pressure[cell_of_[j]];
    rhs_elim_[k] = rhs_of(j);
  }
  correction_.resize(cell_of_.size());
  for (;;) {
    last_backward_error_ = backward_error(x_);
    if (last_backward_error_ <= precision_.tolerance) break;
    if (last_corrections_ == precision_.max_corrections) {
      for (std::int64_t k = 0; k < n; ++k)
        rhs_[perm_[k]] = rhs_elim_[k];
      factor_.solve(rhs_.data(), rhs_.data());
      for (std::int64_t k = 0; k < n; ++k)
        x_[k] = rhs_[perm_[k]];
      last_fell_back_ = true;
      break;
    }
    factor_.solve_single_permuted(residual_.data(), correction_.data());
    ++last_corrections_;
#pragma omp parallel for schedule(static) if (n >= min_parallel_items())
    for (std::int64_t k = 0; k < n; ++k)
      x_[k] += correction_[k];
  }
#pragma omp parallel for schedule(static) if (nc >= min_parallel_items())
  for (std::int64_t c = 0; c < nc; ++c)
    pressure[c] = slot_[c] >= 0 ? x_[slot_[c]] : known_pressure_[c];
}

void PressureSolver::set_precision(const SolvePrecision& p) {
  precision_ = p;
}

double PressureSolver::backward_error(const std::vector<double>& x) {
  const auto n = static_cast<std::int64_t>(x.size());
  residual_.resize(x.size());
  double worst = 0;
  int not_finite = 0;
  // Componentwise (Oettli-Prager): per row |b - A x| / (|A| |x| + |b|); a max,
  // so the reduction gives the same bits in any order (thread count).
#pragma omp parallel for schedule(static)                                                          \
    reduction(max                                                                                  \
              : worst, not_finite) if (n >= min_parallel_items())
  for (std::int64_t j = 0; j < n; ++j) {
    double ax = diag_[j] * x[j];
    double scale = std::abs(ax) + std::abs(rhs_elim_[j]);
    for (int f = 0; f < 4; ++f)
      if (neighbour_[j][f] >= 0) {
        const double term = coupling_[j][f] * x[neighbour_[j][f]];
        ax += term;
        scale += std::abs(term);
      }
    const double r = rhs_elim_[j] - ax;
    residual_[j] = r;
    if (!std::isfinite(r)) not_finite = 1;
    const double e = r == 0 ? 0.0 : std::abs(r) / scale; // inf where scale is 0
    worst = std::max(worst, e);
  }
  return not_finite ? std::numeric_limits<double>::infinity() : worst;
}

} // namespace gouge::pfv
