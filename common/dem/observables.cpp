#include "dem/observables.hpp"

#include "core/errors.hpp"
#include "core/parallel.hpp"
#include "dem/linear_coulomb_contact.hpp"

#include <cmath>
#include <sstream>

namespace gouge {

double sphere_slab_volume(double y, double r, double a, double b) {
  // Volume of the sphere below the plane at height t (relative to the centre): the cap
  // of height h = r + t, π h² (3r − h) / 3, clamped to [0, 4/3 π r³].
  auto below = [r](double t) {
    const double h = std::clamp(r + t, 0.0, 2 * r);
    return M_PI * h * h * (3 * r - h) / 3;
  };
  return std::max(0.0, below(b - y) - below(a - y));
}

Observables measure(const Scene& s, double tan_phi, double band_exclusion) {
  Observables o;
  const auto& P = s.particles;
  o.normal_stress = s.plates[kTop].force.y() / s.cell.area();
  o.shear_stress = -s.plates[kTop].force.x() / s.cell.area();
  o.gap = s.gap();
  o.slip = s.plates[kTop].position.x();
  o.slip_velocity = s.plates[kTop].velocity.x();
  const double yb = s.plates[kBottom].position.y(), yt = s.plates[kTop].position.y();
  const double a = yb + band_exclusion, b = yt - band_exclusion;
  double solid = 0, solid_free = 0, solid_band = 0, free_force = 0;
  std::int64_t n_free = 0;
  for (std::size_t p = 0; p < P.size(); ++p) {
    const double r = P.radius[p];
    const double volume = 4.0 / 3.0 * M_PI * r * r * r;
    solid += volume;
    if (b > a) solid_band += sphere_slab_volume(P.position[p].y(), r, a, b);
    if (!P.is_free(p)) continue;
    solid_free += volume;
    ++n_free;
    o.kinetic_energy += 0.5 * P.mass[p] * P.velocity[p].squaredNorm() +
                        0.5 * P.inertia[p] * P.angular_velocity[p].squaredNorm();
    free_force += P.force[p].norm();
    o.max_velocity = std::max(o.max_velocity, P.velocity[p].norm());
  }
  o.porosity_gap = o.gap > 0 ? 1 - solid / (o.gap * s.cell.area()) : 0;
  o.porosity_free_particles = o.gap > 0 ? 1 - solid_free / (o.gap * s.cell.area()) : 0;
  o.porosity_band = b > a ? 1 - solid_band / ((b - a) * s.cell.area()) : 0;
  double contact_force = 0;
  std::int64_t touching = 0;
  for (const Contact& c : s.contacts) {
    if (!c.touching()) continue;
    ++touching;
    (c.with_plate() ? o.plate_contacts : o.contacts) += 1;
    if (is_sliding(c, tan_phi)) ++o.sliding;
    contact_force += (c.normal_force * c.normal + c.shear_force).norm();
  }
  o.coordination = n_free > 0 ? 2.0 * o.contacts / n_free : 0;
  o.unbalanced_force = (touching > 0 && contact_force > 0 && n_free > 0)
                           ? (free_force / n_free) / (contact_force / touching)
                           : 1.0;
  return o;
}

void check_finite(const Scene& s, double max_speed) {
  const auto& P = s.particles;
  // Called every step: a branch-free scan without square roots first (a NaN or inf fails
  // every comparison, so `!(x <= limit)` catches it), the message only when it fails.
  // Both threads share the scan (an OR, the same answer in any order): on one thread it
  // took 3.5% of a 12,000-sphere dry step, with the other thread waiting.
  const double max2 = max_speed * max_speed;
  const auto n = static_cast<std::ptrdiff_t>(P.size());
  int bad = 0;
#pragma omp parallel for schedule(static) reduction(| : bad) if (n >= min_parallel_items())
  for (std::ptrdiff_t p = 0; p < n; ++p)
    bad |= !(P.velocity[p].squaredNorm() <= max2) |
           !(P.position[p].squaredNorm() + P.angular_velocity[p].squaredNorm() < INFINITY);
  if (bad)
    for (std::size_t p = 0; p < P.size(); ++p) {
      const bool finite = P.position[p].allFinite() && P.velocity[p].allFinite() &&
                          P.angular_velocity[p].allFinite();
      const double v = finite ? P.velocity[p].norm() : 0;
      if (!finite || v > max_speed) {
        std::ostringstream m;
        m << "step " << s.clock.step << ": particle " << P.id[p]
          << (finite ? " runs away (speed " + std::to_string(v) + " m/s)"
                     : " has a non-finite position or velocity");
        throw NumericalError(m.str());
      }
    }
  for (int k = 0; k < 2; ++k)
    if (!s.plates[k].position.allFinite() || !s.plates[k].force.allFinite())
      throw NumericalError("step " + std::to_string(s.clock.step) + ": plate " +
                           (k == kBottom ? "bottom" : "top") + " has a non-finite state");
}

} // namespace gouge
