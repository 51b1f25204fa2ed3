#include "pfv/fluid_forces.hpp"

#include "core/parallel.hpp"
#include "pfv/pore_geometry.hpp"
#include "pfv/pressure_solver.hpp"

namespace gouge::pfv {

void throat_pressure_drops(const PoreNetwork& net, std::span<const double> pressure,
                           const Vec3& gradient, std::span<double> drop) {
  const auto nt = static_cast<std::int64_t>(net.throat_count());
#pragma omp parallel for schedule(static) if (nt >= min_parallel_items())
  for (std::int64_t t = 0; t < nt; ++t) {
    const auto& c = net.throat_cells[t];
    drop[t] = pressure[c[0]] - pressure[c[1]] - throat_pressure_jump(net, t, gradient);
  }
}

void particle_fluid_forces(const PoreNetwork& net, std::span<const double> drop,
                           std::span<Vec3> force, std::span<Vec3> pressure_part,
                           std::span<Vec3> drag_part) {
  const auto np = static_cast<std::int64_t>(net.particle_slot_offset.size()) - 1;
  const bool parts = !pressure_part.empty() && !drag_part.empty();
  if (!parts) {
    // The per-step path: one streamed pass over the slots' force weights.
#pragma omp parallel for schedule(static) if (np >= min_parallel_items())
    for (std::int64_t p = 0; p < np; ++p) {
      Vec3 f = Vec3::Zero();
      for (std::int32_t q = net.particle_slot_offset[p]; q < net.particle_slot_offset[p + 1]; ++q)
        f += drop[net.particle_slot_throat[q]] * net.particle_slot_force[q];
      force[p] = f;
    }
    return;
  }
#pragma omp parallel for schedule(static) if (np >= min_parallel_items())
  for (std::int64_t p = 0; p < np; ++p) {
    Vec3 fp = Vec3::Zero(), fd = Vec3::Zero();
    for (std::int32_t q = net.particle_slot_offset[p]; q < net.particle_slot_offset[p + 1]; ++q) {
      const std::int32_t slot = net.particle_slot[q];
      const std::int32_t t = slot / 3, i = slot % 3;
      const Vec3 dn = drop[t] * net.throat_normal[t];
      fp += net.throat_section_area[t][i] * dn;
      fd += net.throat_drag_area[t][i] * dn;
    }
    force[p] = fp + fd;
    pressure_part[p] = fp;
    drag_part[p] = fd;
  }
}

std::array<Vec3, 2> plate_fluid_forces(const PoreNetwork& net, std::span<const double> pressure) {
  std::array<double, 2> push{0.0, 0.0};
  for (std::size_t c = 0; c < net.cell_count(); ++c) {
    if (net.plate_area[c] == 0) continue;
    const int k = net.touches_plate(c, kBottom) ? kBottom : kTop;
    push[k] += pressure[c] * net.plate_area[c];
  }
  return {-push[kBottom] * plate_inward(kBottom), -push[kTop] * plate_inward(kTop)};
}

} // namespace gouge::pfv
