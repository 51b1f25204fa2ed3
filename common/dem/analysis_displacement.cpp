#include "dem/analysis_displacement.hpp"

#include "core/errors.hpp"

#include <unordered_map>

namespace gouge {

std::vector<Vec3> displacement_since(const Scene& reference, const Scene& current) {
  std::unordered_map<std::int64_t, std::size_t> index;
  index.reserve(reference.particles.size());
  for (std::size_t p = 0; p < reference.particles.size(); ++p)
    index.emplace(reference.particles.id[p], p);
  std::vector<Vec3> d(current.particles.size());
  for (std::size_t p = 0; p < current.particles.size(); ++p) {
    const auto it = index.find(current.particles.id[p]);
    if (it == index.end())
      throw UserError("particle id " + std::to_string(current.particles.id[p]) +
                      " is not in the reference checkpoint");
    d[p] = current.cell.shortest(current.particles.position[p] -
                                 reference.particles.position[it->second]);
  }
  return d;
}

} // namespace gouge
