#include "packings.hpp"

#include "core/random.hpp"

#include <algorithm>
#include <cmath>

namespace gouge::pfv::testing {

namespace {

void init_particles(Scene& s, std::size_t n) {
  s.particles.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    s.particles.id[i] = static_cast<std::int64_t>(i);
    const double r = s.particles.radius[i];
    s.particles.mass[i] = 2600.0 * 4.0 / 3.0 * M_PI * r * r * r;
    s.particles.inertia[i] = 0.4 * s.particles.mass[i] * r * r;
  }
}

} // namespace

Scene random_packing(const RandomPackingSpec& spec) {
  Scene s;
  Random rng(spec.seed);
  // Sites of a jittered grid, so that the density is uniform across the layer
  // (independent uniform positions leave +-15% density fluctuations between
  // slabs of 50 spheres, which relaxation does not smooth out).
  const double l = spec.cell;
  const double d_mean = 0.5 * (spec.diameter_min + spec.diameter_max);
  const double v_mean = M_PI / 6 * d_mean * d_mean * d_mean * 1.2;
  const double spacing = std::cbrt(v_mean / spec.solid_fraction);
  const int gx = std::max(1, static_cast<int>(std::lround(l / spacing)));
  const int gy = std::max(1, static_cast<int>(std::lround(spec.count / double(gx * gx))));
  const std::size_t n = static_cast<std::size_t>(gx) * gy * gx;
  std::vector<double> radius(n);
  double v_solid = 0;
  for (std::size_t i = 0; i < n; ++i) {
    radius[i] = 0.5 * rng.uniform(spec.diameter_min, spec.diameter_max);
    v_solid += 4.0 / 3.0 * M_PI * std::pow(radius[i], 3);
  }
  const double h = v_solid / (spec.solid_fraction * l * l);
  s.cell.size = Vec3(l, h, l);
  s.plates[kBottom].position = Vec3::Zero();
  s.plates[kTop].position = Vec3(0, h, 0);
  s.particles.resize(n);
  s.particles.radius = radius;
  std::vector<Vec3> x(n);
  {
    std::size_t i = 0;
    const double ax = l / gx, ay = h / gy;
    for (int ix = 0; ix < gx; ++ix)
      for (int iy = 0; iy < gy; ++iy)
        for (int iz = 0; iz < gx; ++iz, ++i)
          x[i] =
              Vec3((ix + 0.5 + rng.uniform(-0.3, 0.3)) * ax,
                   std::clamp((iy + 0.5 + rng.uniform(-0.3, 0.3)) * ay, radius[i], h - radius[i]),
                   (iz + 0.5 + rng.uniform(-0.3, 0.3)) * ax);
  }

  // Jacobi overlap relaxation on a cell list.
  const double rmax = 0.5 * spec.diameter_max;
  const int nb = std::max(1, static_cast<int>(std::floor(l / (2 * rmax))));
  const int ny = std::max(1, static_cast<int>(std::floor(h / (2 * rmax))));
  std::vector<Vec3> dx(n);
  std::vector<std::vector<int>> bins(static_cast<std::size_t>(nb * nb * ny));
  for (int it = 0; it < spec.iterations; ++it) {
    for (auto& b : bins)
      b.clear();
    auto bin_of = [&](const Vec3& p, int& bx, int& by, int& bz) {
      bx = std::min(nb - 1, std::max(0, static_cast<int>(p.x() / l * nb)));
      by = std::min(ny - 1, std::max(0, static_cast<int>(p.y() / h * ny)));
      bz = std::min(nb - 1, std::max(0, static_cast<int>(p.z() / l * nb)));
    };
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = s.cell.wrap(x[i]);
      int bx, by, bz;
      bin_of(x[i], bx, by, bz);
      bins[(bx * ny + by) * nb + bz].push_back(static_cast<int>(i));
    }
    std::fill(dx.begin(), dx.end(), Vec3::Zero());
    for (std::size_t i = 0; i < n; ++i) {
      int bx, by, bz;
      bin_of(x[i], bx, by, bz);
      // Distinct neighbour bins (a period of fewer than 3 bins wraps onto itself).
      std::vector<int> xs, zs;
      for (int o = -1; o <= 1; ++o) {
        const int cx = (bx + o + nb) % nb, cz = (bz + o + nb) % nb;
        if (std::find(xs.begin(), xs.end(), cx) == xs.end()) xs.push_back(cx);
        if (std::find(zs.begin(), zs.end(), cz) == zs.end()) zs.push_back(cz);
      }
      for (int cx : xs)
        for (int oy = -1; oy <= 1; ++oy)
          for (int cz : zs) {
            const int cy = by + oy;
            if (cy < 0 || cy >= ny) continue;
            for (int j : bins[(cx * ny + cy) * nb + cz]) {
              if (j <= static_cast<int>(i)) continue;
              const Vec3 d = s.cell.shortest(x[j] - x[i]);
              const double dist = d.norm();
              const double overlap = radius[i] + radius[j] - dist;
              if (overlap > 0 && dist > 0) {
                const Vec3 push = 0.3 * overlap * d / dist;
                dx[i] -= push;
                dx[j] += push;
              }
            }
          }
    }
    for (std::size_t i = 0; i < n; ++i) {
      x[i] += dx[i];
      x[i].y() = std::clamp(x[i].y(), radius[i], h - radius[i]);
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    s.particles.position[i] = s.cell.wrap(x[i]);
  init_particles(s, n);
  return s;
}

Scene cubic_lattice(int nx, int ny, int nz, double r, double a) {
  Scene s;
  const std::size_t n = static_cast<std::size_t>(nx) * ny * nz;
  s.particles.resize(n);
  s.cell.size = Vec3(nx * a, ny * a, nz * a);
  s.plates[kBottom].position = Vec3::Zero();
  s.plates[kTop].position = Vec3(0, ny * a, 0);
  std::size_t i = 0;
  for (int ix = 0; ix < nx; ++ix)
    for (int iy = 0; iy < ny; ++iy)
      for (int iz = 0; iz < nz; ++iz, ++i) {
        s.particles.radius[i] = r;
        s.particles.position[i] = Vec3((ix + 0.5) * a, (iy + 0.5) * a, (iz + 0.5) * a);
      }
  init_particles(s, n);
  return s;
}

void add_spring_forces(Scene& s, double modulus) {
  const std::size_t n = s.particles.size();
  auto& P = s.particles;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const Vec3 d = s.cell.shortest(P.position[j] - P.position[i]);
      const double dist = d.norm(), ri = P.radius[i], rj = P.radius[j];
      const double overlap = ri + rj - dist;
      if (overlap <= 0) continue;
      const Vec3 f = 2 * modulus * ri * rj / (ri + rj) * overlap * d / dist; // on j
      P.force[j] += f;
      P.force[i] -= f;
    }
    for (int k = 0; k < 2; ++k) {
      const double h = k == kBottom ? P.position[i].y() - s.plates[k].position.y()
                                    : s.plates[k].position.y() - P.position[i].y();
      const double overlap = P.radius[i] - h;
      if (overlap <= 0) continue;
      const double f = 2 * modulus * P.radius[i] * overlap;
      P.force[i].y() += k == kBottom ? f : -f;
      s.plates[k].force.y() += k == kBottom ? -f : f;
    }
  }
}

void leapfrog(Scene& s) {
  auto& P = s.particles;
  for (std::size_t i = 0; i < P.size(); ++i) {
    P.velocity[i] += P.force[i] / P.mass[i] * s.clock.dt;
    P.position[i] = s.cell.wrap(P.position[i] + P.velocity[i] * s.clock.dt);
    P.force[i] = Vec3::Zero();
  }
  for (auto& pl : s.plates)
    pl.force = Vec3::Zero();
  ++s.clock.step;
  s.clock.time += s.clock.dt;
}

double mean_diameter(const Scene& s) {
  double d = 0;
  for (double r : s.particles.radius)
    d += 2 * r;
  return d / static_cast<double>(s.particles.size());
}

double porosity(const Scene& s) {
  double v = 0;
  for (double r : s.particles.radius)
    v += 4.0 / 3.0 * M_PI * r * r * r;
  return 1.0 - v / (s.gap() * s.cell.area());
}

} // namespace gouge::pfv::testing
