#include "dem/contact_effect.hpp"
#include "core/parallel.hpp"

#include <algorithm>
#include <chrono>
#include <limits>

namespace gouge {

namespace {
double smallest_radius(const Particles& p) {
  double r = std::numeric_limits<double>::infinity();
  for (double x : p.radius)
    r = std::min(r, x);
  return std::isfinite(r) ? r : 0;
}
} // namespace

ContactEffect::ContactEffect(const ContactEffectParams& params, const Scene& scene)
    : params_(params), tan_phi_(params.law.tan_friction()),
      search_({params.skin_factor * smallest_radius(scene.particles)}) {}

void ContactEffect::set_friction_angle(double rad) {
  params_.law.friction_angle_rad = rad;
  tan_phi_ = params_.law.tan_friction();
}

namespace {
double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
} // namespace

void ContactEffect::before_forces(Scene& scene) {
  const double t0 = now();
  if (search_.needs_rebuild(scene) || scene.contacts.size() != pairs_.size()) rebuild(scene);
  timings_.neighbour_search += now() - t0;
}

void ContactEffect::rebuild(Scene& scene) {
  search_.build(scene, pairs_);
  // Carry the history of every pair that was already in the list (both lists sorted).
  std::vector<Contact> next(pairs_.size());
  std::size_t old = 0;
  const auto& prev = scene.contacts;
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const auto key = pairs_[k];
    while (old < prev.size() && std::make_pair(prev[old].i, prev[old].j) < key)
      ++old;
    if (old < prev.size() && prev[old].i == key.first && prev[old].j == key.second)
      next[k] = prev[old];
    else {
      next[k].i = key.first;
      next[k].j = key.second;
    }
  }
  scene.contacts.swap(next);
  results_.assign(pairs_.size(), JSideResult{});

  // Contacts are sorted by i: first_contact_[i] .. first_contact_[i + 1] are i's own.
  // gather_entries_ lists, per particle j, the particle contacts (i, j) in list order.
  const std::size_t n = scene.particles.size();
  first_contact_.assign(n + 1, 0);
  gather_offsets_.assign(n + 1, 0);
  plate_contacts_.clear();
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    ++first_contact_[pairs_[k].first + 1];
    if (pairs_[k].second >= 0)
      ++gather_offsets_[pairs_[k].second + 1];
    else
      plate_contacts_.push_back(static_cast<std::int32_t>(k));
  }
  for (std::size_t p = 0; p < n; ++p) {
    first_contact_[p + 1] += first_contact_[p];
    gather_offsets_[p + 1] += gather_offsets_[p];
  }
  gather_entries_.resize(gather_offsets_[n]);
  std::vector<std::int32_t> fill(gather_offsets_.begin(), gather_offsets_.end() - 1);
  for (std::size_t k = 0; k < pairs_.size(); ++k)
    if (pairs_[k].second >= 0)
      gather_entries_[fill[pairs_[k].second]++] = static_cast<std::int32_t>(k);
}

void ContactEffect::add_forces(Scene& scene) {
  const double t0 = now();
  auto& P = scene.particles;
  auto& contacts = scene.contacts;
  const double E = params_.law.contact_modulus;
  const double ratio = params_.law.stiffness_ratio;
  const double dt = scene.clock.dt;
  const double tan_phi = tan_phi_;
  const Vec3 inverse_size = scene.cell.inverse_size();
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(P.size());

  // Pass 1, per particle i over its own contacts (i, j > i) in list order: the law, the
  // reaction on i summed at once, the action on j stored for pass 2.
#pragma omp parallel for schedule(static) if (n >= min_parallel_items())
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const double ri = P.radius[i];
    const Vec3 xi = P.position[i], vi = P.velocity[i], wi = P.angular_velocity[i];
    Vec3 fi = Vec3::Zero(), ti = Vec3::Zero();
    for (std::int32_t k = first_contact_[i]; k < first_contact_[i + 1]; ++k) {
      Contact& c = contacts[k];
      JSideResult& r = results_[k];
      ContactKinematics kin;
      double kn, arm_i, arm_j;
      if (c.j >= 0) {
        const int j = c.j;
        const double rj = P.radius[j];
        const Vec3 d = scene.cell.shortest(P.position[j] - xi, inverse_size);
        const double dist2 = d.squaredNorm();
        const double reach = ri + rj;
        if (dist2 >= reach * reach) {
          if (c.touching) { // contact lost: no force, no history (new pairs start at 0)
            c = Contact{c.i, c.j};
            r = JSideResult{};
          }
          continue;
        }
        const double dist = std::sqrt(dist2);
        kin.overlap = reach - dist;
        kin.normal = d * (1.0 / dist);
        arm_i = ri - 0.5 * kin.overlap;
        arm_j = rj - 0.5 * kin.overlap;
        const Vec3 wj = P.angular_velocity[j];
        kin.relative_velocity = (P.velocity[j] - vi) - (arm_j * wj + arm_i * wi).cross(kin.normal);
        kin.spin_sum = wi + wj;
        kn = normal_stiffness(E, ri, rj);
      } else {
        const int plate = c.j == kBottomPlateIndex ? kBottom : kTop;
        const double face = scene.plates[plate].position.y();
        const double gap = plate == kBottom ? xi.y() - face : face - xi.y();
        if (gap >= ri) {
          if (c.touching) {
            c = Contact{c.i, c.j};
            r = JSideResult{};
          }
          continue;
        }
        kin.overlap = ri - gap;
        kin.normal = Vec3(0, plate == kBottom ? -1.0 : 1.0, 0);
        arm_i = ri - 0.5 * kin.overlap;
        arm_j = 0;
        kin.relative_velocity = scene.plates[plate].velocity - vi - arm_i * wi.cross(kin.normal);
        kin.spin_sum = wi;
        kn = normal_stiffness(E, ri, ri);
      }
      const ContactResult res = update_contact(c, kin, kn, ratio, tan_phi, dt);
      fi -= res.force;
      ti -= arm_i * res.moment_dir;
      r.force = res.force;
      r.torque = -arm_j * res.moment_dir;
    }
    P.force[i] += fi;
    P.torque[i] += ti;
  }

  const double t1 = now();
  timings_.contact_law += t1 - t0;
  // Pass 2, per particle j: the actions of its contacts (i < j, j), in list order. Pairs
  // that do not touch hold zero results, so they add nothing and need no test.
#pragma omp parallel for schedule(static) if (n >= min_parallel_items())
  for (std::ptrdiff_t j = 0; j < n; ++j) {
    Vec3 f = Vec3::Zero(), t = Vec3::Zero();
    for (std::int32_t e = gather_offsets_[j]; e < gather_offsets_[j + 1]; ++e) {
      const JSideResult& r = results_[gather_entries_[e]];
      f += r.force;
      t += r.torque;
    }
    P.force[j] += f;
    P.torque[j] += t;
  }
  for (std::int32_t k : plate_contacts_)
    scene.plates[contacts[k].j == kBottomPlateIndex ? kBottom : kTop].force += results_[k].force;
  timings_.gather += now() - t1;
}

} // namespace gouge
