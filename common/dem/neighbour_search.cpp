#include "dem/neighbour_search.hpp"
#include "core/parallel.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <omp.h>

namespace gouge {

bool NeighbourSearch::needs_rebuild(const Scene& scene) const {
  if (!built_for(scene)) return true;
  // A pair left out had a gap of at least the skin at the build, so it can touch only
  // once its two bodies have moved the skin between them: rebuild when the two largest
  // displacements (particles and plates) add up to it. Not when one body has moved half
  // of it: an undamped rattler ringing in its cage (paper shear, strain 0.06: one of
  // the smallest spheres at 10-20 m/s, 3 um peak to peak) then forced a rebuild every
  // ~11 steps, 42% of the step, while nothing near it moved.
  const auto& pos = scene.particles.position;
  const auto n = static_cast<std::ptrdiff_t>(pos.size());
  const Vec3 inverse = scene.cell.inverse_size(), size = scene.cell.size;
  const int team = n >= min_parallel_items() ? omp_get_max_threads() : 1;
  std::array<double, 2>* const largest = displacement_scratch(team); // squared, per thread
#pragma omp parallel num_threads(team)
  {
    double first = 0, second = 0;
#pragma omp for schedule(static) nowait
    for (std::ptrdiff_t p = 0; p < n; ++p)
      keep_two_largest(displacement2(p, pos[p], inverse, size), first, second);
    largest[omp_get_thread_num()] = {first, second};
  }
  return exceeds_skin(largest, team, scene);
}

bool NeighbourSearch::exceeds_skin(const std::array<double, 2>* largest2, int count,
                                   const Scene& scene) const {
  double first = 0, second = 0;
  for (int t = 0; t < count; ++t) {
    keep_two_largest(std::sqrt(largest2[t][0]), first, second);
    keep_two_largest(std::sqrt(largest2[t][1]), first, second);
  }
  for (int k = 0; k < 2; ++k)
    keep_two_largest(std::abs(scene.plates[k].position.y() - reference_plate_y_[k]), first, second);
  return first + second >= params_.skin;
}

namespace {

/// A particle as the build reads it, copied in bin order: a neighbour bin's candidates
/// are then read from consecutive memory, and three bins side by side along x (one row
/// of the bin grid) from one run of it.
struct BinItem {
  double x, y, z, radius;
  std::int32_t particle, group;
};

} // namespace

void NeighbourSearch::build(const Scene& scene,
                            std::vector<std::pair<std::int32_t, std::int32_t>>& pairs) {
  const auto& P = scene.particles;
  const std::size_t n = P.size();
  const double skin = params_.skin;
  double rmax = 0, ymin = INFINITY, ymax = -INFINITY;
  for (std::size_t p = 0; p < n; ++p) {
    rmax = std::max(rmax, P.radius[p]);
    ymin = std::min(ymin, P.position[p].y());
    ymax = std::max(ymax, P.position[p].y());
  }
  const double bin = 2 * rmax + skin;
  const Vec3 L = scene.cell.size;
  const int nx = std::max(1, static_cast<int>(std::floor(L.x() / bin)));
  const int nz = std::max(1, static_cast<int>(std::floor(L.z() / bin)));
  const int ny = std::max(1, static_cast<int>(std::floor((ymax - ymin) / bin)) + 1);
  const double bx = L.x() / nx, bz = L.z() / nz;
  auto bin_of = [&](const Vec3& x, int& ix, int& iy, int& iz) {
    ix = std::clamp(static_cast<int>(std::floor(x.x() / bx)), 0, nx - 1);
    iz = std::clamp(static_cast<int>(std::floor(x.z() / bz)), 0, nz - 1);
    iy = std::clamp(static_cast<int>(std::floor((x.y() - ymin) / bin)), 0, ny - 1);
  };
  const std::size_t nbins = static_cast<std::size_t>(nx) * ny * nz;
  std::vector<std::int32_t> bin_start(nbins + 1, 0);
  std::vector<std::int32_t> bin_index(n);
  for (std::size_t p = 0; p < n; ++p) {
    int ix, iy, iz;
    bin_of(P.position[p], ix, iy, iz);
    bin_index[p] = static_cast<std::int32_t>((static_cast<std::size_t>(iy) * nz + iz) * nx + ix);
    ++bin_start[bin_index[p] + 1];
  }
  for (std::size_t b = 0; b < nbins; ++b)
    bin_start[b + 1] += bin_start[b];
  std::vector<BinItem> items(n);
  {
    std::vector<std::int32_t> fill(bin_start.begin(), bin_start.end() - 1);
    for (std::size_t p = 0; p < n; ++p) {
      const Vec3& x = P.position[p];
      items[fill[bin_index[p]]++] = {
          x.x(), x.y(), x.z(), P.radius[p], static_cast<std::int32_t>(p), P.group[p]};
    }
  }
  // The neighbour bins along z (distinct ones when the axis has fewer than three), and
  // along x as at most two runs of consecutive bins within a row: [first, last) pairs.
  struct Runs {
    int count = 0;
    std::array<std::array<int, 2>, 2> run{};
  };
  std::vector<Runs> x_runs(nx);
  for (int ix = 0; ix < nx; ++ix) {
    Runs& r = x_runs[ix];
    if (nx < 3)
      r.run[r.count++] = {0, nx};
    else if (ix == 0)
      r.run[r.count++] = {0, 2}, r.run[r.count++] = {nx - 1, nx};
    else if (ix == nx - 1)
      r.run[r.count++] = {0, 1}, r.run[r.count++] = {nx - 2, nx};
    else
      r.run[r.count++] = {ix - 1, ix + 2};
  }
  std::vector<std::array<int, 3>> z_bins(nz);
  std::vector<int> z_count(nz, 0);
  for (int iz = 0; iz < nz; ++iz)
    for (int d = -1; d <= 1; ++d) {
      const int jz = ((iz + d) % nz + nz) % nz;
      if (std::find(z_bins[iz].begin(), z_bins[iz].begin() + z_count[iz], jz) ==
          z_bins[iz].begin() + z_count[iz])
        z_bins[iz][z_count[iz]++] = jz;
    }
  const Vec3 inverse = scene.cell.inverse_size();

  const double y_bottom = scene.plates[kBottom].position.y();
  const double y_top = scene.plates[kTop].position.y();
  const int nthreads = std::ptrdiff_t(n) >= min_parallel_items() ? omp_get_max_threads() : 1;
  // Each pair is tested once, from the particle in the lower bin (from the lower particle
  // within one bin): the test is symmetric to the bit (x_j − x_i is exactly −(x_i − x_j),
  // and nearbyint is odd), so this finds the pairs that testing both ways would. Found as
  // (lower, higher), per thread; then counted, placed and sorted per particle i.
  std::vector<std::vector<std::pair<std::int32_t, std::int32_t>>>& found = found_;
  found.resize(nthreads);
#pragma omp parallel num_threads(nthreads)
  {
    auto& out = found[omp_get_thread_num()];
    out.clear();
#pragma omp for schedule(static)
    for (std::size_t pi = 0; pi < n; ++pi) {
      const auto i = static_cast<std::int32_t>(pi);
      const int gi = P.group[i];
      const Vec3 xi = P.position[i];
      const double ri = P.radius[i];
      if (gi != 2 && y_top - xi.y() - ri < skin) out.emplace_back(i, kTopPlateIndex);
      if (gi != 1 && xi.y() - ri - y_bottom < skin) out.emplace_back(i, kBottomPlateIndex);
      // gap < skin as |d|² < (r_i + r_j + skin)², without a square root, widened by 1e-10
      // relative so that it holds every pair whose rounded gap is below the skin (the few
      // it adds, ~1e-14 m beyond, are candidates that do not touch: they change no
      // force). Pairs of one plate's glued particles left out. The tests are combined
      // without branches, and so is j > i in i's own bin: alone it would be a coin toss
      // for the branch predictor.
      auto scan = [&](const BinItem* it, const BinItem* last, std::int32_t above) {
        for (; it != last; ++it) {
          double dx = it->x - xi.x(), dz = it->z - xi.z();
          const double dy = it->y - xi.y();
          dx -= L.x() * std::nearbyint(dx * inverse.x());
          dz -= L.z() * std::nearbyint(dz * inverse.z());
          const double reach = ri + it->radius + skin;
          const bool near = (dx * dx + dy * dy) + dz * dz < reach * reach * (1 + 1e-10);
          const bool glued_together = gi != 0 && gi == it->group;
          if (near & (it->particle > above) & !glued_together)
            out.emplace_back(std::min(i, it->particle), std::max(i, it->particle));
        }
      };
      int ix, iy, iz;
      bin_of(xi, ix, iy, iz);
      const std::size_t own_row = static_cast<std::size_t>(iy) * nz + iz;
      for (int jy = std::max(0, iy - 1); jy <= std::min(ny - 1, iy + 1); ++jy)
        for (int c = 0; c < z_count[iz]; ++c) {
          const std::size_t row = static_cast<std::size_t>(jy) * nz + z_bins[iz][c];
          if (row < own_row) continue;
          const Runs& runs = x_runs[ix];
          for (int r = 0; r < runs.count; ++r) {
            int first = runs.run[r][0], last = runs.run[r][1];
            if (row == own_row) {
              if (last <= ix) continue; // bins below i's own
              if (first < ix) first = ix;
              // i's own bin: the particles after i.
              if (first == ix) {
                scan(items.data() + bin_start[row * nx + ix],
                     items.data() + bin_start[row * nx + ix + 1], i);
                ++first;
              }
            }
            scan(items.data() + bin_start[row * nx + first],
                 items.data() + bin_start[row * nx + last], -1);
          }
        }
    }
  }
  // Sorted by (i, j): counted per i, placed, then each i's few sorted (the plates' negative
  // indices first). The same list whatever the thread count.
  std::vector<std::int32_t>& start = pair_start_;
  start.assign(n + 1, 0);
  for (const auto& l : found)
    for (const auto& pr : l)
      ++start[pr.first + 1];
  for (std::size_t p = 0; p < n; ++p)
    start[p + 1] += start[p];
  pairs.resize(start[n]);
  {
    std::vector<std::int32_t> fill(start.begin(), start.end() - 1);
    for (const auto& l : found)
      for (const auto& pr : l)
        pairs[fill[pr.first]++] = pr;
  }
  // A few pairs each (3.4 in the paper's shear): insertion sort, on their j alone.
#pragma omp parallel for schedule(static) num_threads(nthreads)
  for (std::size_t p = 0; p < n; ++p)
    for (std::int32_t k = start[p] + 1; k < start[p + 1]; ++k) {
      const std::int32_t j = pairs[k].second;
      std::int32_t m = k;
      for (; m > start[p] && pairs[m - 1].second > j; --m)
        pairs[m].second = pairs[m - 1].second;
      pairs[m].second = j;
    }

  reference_positions_ = P.position;
  reference_plate_y_[0] = y_bottom;
  reference_plate_y_[1] = y_top;
  built_ = true;
  ++builds_;
}

} // namespace gouge
