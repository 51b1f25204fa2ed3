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
  std::vector<std::int32_t> bin_start(nbins + 1, 0), bin_items(n);
  std::vector<std::int32_t> bin_index(n);
  for (std::size_t p = 0; p < n; ++p) {
    int ix, iy, iz;
    bin_of(P.position[p], ix, iy, iz);
    bin_index[p] = static_cast<std::int32_t>((static_cast<std::size_t>(iy) * nz + iz) * nx + ix);
    ++bin_start[bin_index[p] + 1];
  }
  for (std::size_t b = 0; b < nbins; ++b)
    bin_start[b + 1] += bin_start[b];
  {
    std::vector<std::int32_t> fill(bin_start.begin(), bin_start.end() - 1);
    for (std::size_t p = 0; p < n; ++p)
      bin_items[fill[bin_index[p]]++] = static_cast<std::int32_t>(p);
  }
  // Neighbouring bin offsets along each axis, without repeats when an axis has < 3 bins.
  auto offsets = [](int count, bool periodic) {
    std::vector<int> o;
    for (int d = -1; d <= 1; ++d) {
      if (periodic && count < 3 &&
          std::find(o.begin(), o.end(), ((d % count) + count) % count) != o.end())
        continue;
      o.push_back(periodic && count < 3 ? ((d % count) + count) % count : d);
    }
    return o;
  };
  const auto ox = offsets(nx, true), oz = offsets(nz, true);
  const bool small_x = nx < 3, small_z = nz < 3;
  const Vec3 inverse = scene.cell.inverse_size();

  const double y_bottom = scene.plates[kBottom].position.y();
  const double y_top = scene.plates[kTop].position.y();
  const int nthreads = std::ptrdiff_t(n) >= min_parallel_items() ? omp_get_max_threads() : 1;
  std::vector<std::vector<std::pair<std::int32_t, std::int32_t>>> local(nthreads);
#pragma omp parallel num_threads(nthreads)
  {
    auto& out = local[omp_get_thread_num()];
    out.clear();
    std::vector<std::int32_t> partners;
#pragma omp for schedule(static)
    for (std::size_t pi = 0; pi < n; ++pi) {
      const auto i = static_cast<std::int32_t>(pi);
      const int gi = P.group[i];
      const Vec3 xi = P.position[i];
      const double ri = P.radius[i];
      // Plates first: they sort before particle partners (negative j).
      if (gi != 2 && y_top - xi.y() - ri < skin) out.emplace_back(i, kTopPlateIndex);
      if (gi != 1 && xi.y() - ri - y_bottom < skin) out.emplace_back(i, kBottomPlateIndex);
      int ix, iy, iz;
      bin_of(xi, ix, iy, iz);
      partners.clear();
      for (int dy = -1; dy <= 1; ++dy) {
        const int jy = iy + dy;
        if (jy < 0 || jy >= ny) continue;
        for (int dz : oz) {
          const int jz = small_z ? dz : ((iz + dz) % nz + nz) % nz;
          for (int dx : ox) {
            const int jx = small_x ? dx : ((ix + dx) % nx + nx) % nx;
            const std::size_t b = (static_cast<std::size_t>(jy) * nz + jz) * nx + jx;
            // A bin's items are in increasing particle order: start past i.
            const std::int32_t* const first = bin_items.data() + bin_start[b];
            const std::int32_t* const last = bin_items.data() + bin_start[b + 1];
            for (const std::int32_t* it = std::upper_bound(first, last, i); it != last; ++it) {
              const std::int32_t j = *it;
              const int gj = P.group[j];
              if (gi != 0 && gi == gj) continue;
              // gap < skin as |d|² < (r_i + r_j + skin)², without a square root, widened
              // by 1e-10 relative so that it holds every pair whose rounded gap is below
              // the skin (the few it adds, ~1e-14 m beyond, are candidates that do not
              // touch: they change no force).
              const double reach = ri + P.radius[j] + skin;
              if (scene.cell.shortest(P.position[j] - xi, inverse).squaredNorm() <
                  reach * reach * (1 + 1e-10))
                partners.push_back(j);
            }
          }
        }
      }
      std::sort(partners.begin(), partners.end());
      for (auto j : partners)
        out.emplace_back(i, j);
    }
  }
  pairs.clear();
  for (const auto& l : local)
    pairs.insert(pairs.end(), l.begin(), l.end());
  // Within one i the plate entries were pushed top (-2) then bottom (-1): already sorted.

  reference_positions_ = P.position;
  reference_plate_y_[0] = y_bottom;
  reference_plate_y_[1] = y_top;
  built_ = true;
  ++builds_;
}

} // namespace gouge
