#include "dem/analysis_slice.hpp"

#include <cmath>

namespace gouge {

double mean_diameter(const Particles& p) {
  if (p.size() == 0) return 0;
  double sum = 0;
  for (double r : p.radius)
    sum += 2 * r;
  return sum / double(p.size());
}

Slice make_slice(const Scene& scene, double thickness_diameters, double center_z) {
  const double lz = scene.cell.size.z();
  Slice s;
  s.center_z = center_z < 0 ? 0.5 * lz : center_z - lz * std::floor(center_z / lz);
  s.thickness = thickness_diameters * mean_diameter(scene.particles);
  return s;
}

double slice_offset(const Slice& slice, double z, double cell_z) {
  const double d = z - slice.center_z;
  return d - cell_z * std::nearbyint(d / cell_z);
}

bool in_slice(const Slice& slice, double z, double cell_z) {
  return std::abs(slice_offset(slice, z, cell_z)) <= 0.5 * slice.thickness;
}

std::vector<std::size_t> particles_in_slice(const Scene& scene, const Slice& slice) {
  std::vector<std::size_t> out;
  for (std::size_t p = 0; p < scene.particles.size(); ++p)
    if (in_slice(slice, scene.particles.position[p].z(), scene.cell.size.z())) out.push_back(p);
  return out;
}

} // namespace gouge
