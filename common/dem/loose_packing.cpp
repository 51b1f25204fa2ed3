#include "dem/loose_packing.hpp"

#include "core/errors.hpp"
#include "core/random.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <numeric>
#include <sys/resource.h>
#include <unistd.h>

namespace gouge {

namespace {

/// Uniform grid over the box for overlap queries during placement.
struct PlacementGrid {
  double bin;
  int nx, ny, nz;
  std::vector<std::vector<std::int32_t>> items;
  PlacementGrid(const Vec3& box, double bin_size)
      : bin(bin_size), nx(std::max(1, int(box.x() / bin_size))),
        ny(std::max(1, int(box.y() / bin_size))), nz(std::max(1, int(box.z() / bin_size))),
        items(std::size_t(nx) * ny * nz) {}
  int ix(double x, double L) const { return std::clamp(int(x / L * nx), 0, nx - 1); }
  int iy(double y, double H) const { return std::clamp(int(y / H * ny), 0, ny - 1); }
  int iz(double z, double L) const { return std::clamp(int(z / L * nz), 0, nz - 1); }
  std::size_t at(int x, int y, int z) const { return (std::size_t(y) * nz + z) * nx + x; }
};

/// The memory this process may still use: the system's available memory, within the
/// address-space limit (ulimit -v) and the cgroup's limit (a batch job's), when set.
double available_memory_bytes() {
  double have = INFINITY;
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  double kb = 0;
  while (meminfo >> key >> kb)
    if (key == "MemAvailable:") have = kb * 1024;
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY)
    have = std::min(have, double(limit.rlim_cur));
  std::ifstream cgroup("/sys/fs/cgroup/memory.max");
  double max = 0;
  if (cgroup >> max && max > 0) have = std::min(have, max);
  return have;
}

/// What generating `sp.count` spheres takes, from the parameters alone (before anything is
/// allocated): the placement arrays and the scene's particle arrays (about 400 bytes a
/// sphere with the checkpoint's copies) and the placement grid's bins (24 bytes each).
double generation_bytes(const SampleParams& sp) {
  const double d = sp.diameter_max;
  const double height = std::max(
      expected_solid_volume(sp) / (sp.initial_solid_fraction * sp.cell_x * sp.cell_z), 4 * d);
  const double bins = std::max(1.0, std::floor(sp.cell_x / d)) *
                      std::max(1.0, std::floor(height / d)) *
                      std::max(1.0, std::floor(sp.cell_z / d));
  return 400 * double(sp.count) + 24 * bins;
}

} // namespace

void check_generation_memory(const SampleParams& sp, const std::string& config_file) {
  const double need = generation_bytes(sp);
  const double have = available_memory_bytes();
  if (need > have) {
    char b[200];
    std::snprintf(b, sizeof b,
                  "[sample] count: %lld spheres need about %.3g GB to generate, more than the "
                  "%.3g GB of memory available",
                  static_cast<long long>(sp.count), need / 1e9, have / 1e9);
    throw UserError(config_file + ": " + b);
  }
}

Scene generate_loose_packing(const SampleParams& sp, const std::string& config_file,
                             const std::function<bool()>& interrupted) {
  check_generation_memory(sp, config_file);
  Random rng(sp.seed);
  const std::size_t n = static_cast<std::size_t>(sp.count);
  std::vector<double> radius(n);
  for (auto& r : radius)
    r = 0.5 * rng.uniform(sp.diameter_min, sp.diameter_max);
  double solid = 0;
  for (double r : radius)
    solid += 4.0 / 3.0 * M_PI * r * r * r;
  const double area = sp.cell_x * sp.cell_z;
  const double height = std::max(solid / (sp.initial_solid_fraction * area), 4 * sp.diameter_max);
  const Vec3 box(sp.cell_x, height, sp.cell_z);
  PeriodicCell cell;
  cell.size = box;

  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return radius[a] > radius[b]; });
  const double rmax = 0.5 * sp.diameter_max;
  PlacementGrid grid(box, 2 * rmax);
  std::vector<Vec3> pos(n);
  const int attempts = 20000;
  for (std::size_t k = 0; k < n; ++k) {
    if (k % 4096 == 0 && interrupted && interrupted())
      throw Interrupted("while placing sphere " + std::to_string(k) + " of " + std::to_string(n) +
                        "; nothing written");
    const std::size_t p = order[k];
    const double r = radius[p];
    bool placed = false;
    for (int a = 0; a < attempts && !placed; ++a) {
      const Vec3 x(rng.uniform(0, box.x()), rng.uniform(r, box.y() - r), rng.uniform(0, box.z()));
      const int gx = grid.ix(x.x(), box.x()), gy = grid.iy(x.y(), box.y()),
                gz = grid.iz(x.z(), box.z());
      bool free = true;
      for (int dy = -1; dy <= 1 && free; ++dy) {
        const int yy = gy + dy;
        if (yy < 0 || yy >= grid.ny) continue;
        for (int dz = -1; dz <= 1 && free; ++dz) {
          const int zz = ((gz + dz) % grid.nz + grid.nz) % grid.nz;
          for (int dx = -1; dx <= 1 && free; ++dx) {
            const int xx = ((gx + dx) % grid.nx + grid.nx) % grid.nx;
            for (std::int32_t q : grid.items[grid.at(xx, yy, zz)]) {
              const double reach = r + radius[q];
              if (cell.shortest(pos[q] - x).squaredNorm() < reach * reach) {
                free = false;
                break;
              }
            }
          }
        }
      }
      if (free) {
        pos[p] = x;
        grid.items[grid.at(gx, gy, gz)].push_back(static_cast<std::int32_t>(p));
        placed = true;
      }
    }
    if (!placed)
      throw UserError(config_file + ": [sample] initial_solid_fraction: could not place sphere " +
                      std::to_string(k) + " of " + std::to_string(n) +
                      " without overlap; lower initial_solid_fraction");
  }

  // Number the spheres in a spatial order (bins along y, then z, then x) so that
  // neighbours are near in memory.
  std::vector<std::size_t> spatial(n);
  std::iota(spatial.begin(), spatial.end(), 0);
  auto key = [&](std::size_t p) {
    return std::make_tuple(grid.iy(pos[p].y(), box.y()), grid.iz(pos[p].z(), box.z()), pos[p].x());
  };
  std::sort(spatial.begin(), spatial.end(),
            [&](std::size_t a, std::size_t b) { return key(a) < key(b); });

  Scene scene;
  scene.cell = cell;
  scene.particles.resize(n);
  auto& P = scene.particles;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t p = spatial[k];
    const double r = radius[p];
    P.id[k] = static_cast<std::int64_t>(k);
    P.radius[k] = r;
    P.mass[k] = sp.density * 4.0 / 3.0 * M_PI * r * r * r;
    P.inertia[k] = 0.4 * P.mass[k] * r * r;
    P.position[k] = pos[p];
  }
  scene.plates[kBottom].position = Vec3(0, 0, 0);
  scene.plates[kTop].position = Vec3(0, height, 0);
  return scene;
}

} // namespace gouge
