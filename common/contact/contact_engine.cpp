#include "contact/contact_engine.hpp"
#include "contact/contact_batch.hpp"
#include "contact/rolling_elastic_plastic.hpp"
#include "core/errors.hpp"
#include "core/parallel.hpp"
#include "core/simd.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <omp.h>
#include <unordered_map>

namespace gouge {

namespace {
/// The scene.state group of the parts' contact history.
constexpr const char* kHistoryGroup = "contact_history";

double smallest_radius(const Particles& p) {
  double r = std::numeric_limits<double>::infinity();
  for (double x : p.radius)
    r = std::min(r, x);
  return std::isfinite(r) ? r : 0;
}
} // namespace

ContactEngine::ContactEngine(const ContactEffectParams& params, const Scene& scene)
    : params_(params), tan_phi_(params.law.tan_friction()),
      search_({params.skin_factor * smallest_radius(scene.particles)}),
      direct_(simd::supports(simd::Lanes::avx2)),
      rolling_(contact_parts::find_part(contact_parts::Role::rolling, params.law.rolling)) {
  contact_parts::find_part(contact_parts::Role::normal, params.law.normal);
  contact_parts::find_part(contact_parts::Role::tangential, params.law.tangential);
  if (rolling_ == contact_parts::PartId::no_rolling) return;
  // The history a checkpoint holds, keyed by particle ids.
  const auto group = scene.state.find(kHistoryGroup);
  if (group == scene.state.end()) return;
  const auto pairs = group->second.find("rolling_pairs");
  const auto moments = group->second.find("rolling_moment");
  if (pairs == group->second.end() || moments == group->second.end() ||
      pairs->second.integer.size() * 3 != moments->second.real.size() * 2)
    throw UserError("/" + std::string(kHistoryGroup) +
                    ": rolling_pairs and rolling_moment must have one row per contact");
  std::unordered_map<std::int64_t, std::int32_t> index_of;
  const auto& id = scene.particles.id;
  for (std::size_t p = 0; p < id.size(); ++p)
    index_of[id[p]] = static_cast<std::int32_t>(p);
  const auto index = [&](std::int64_t code) {
    if (code < 0) return static_cast<std::int32_t>(code); // a plate
    const auto it = index_of.find(code);
    if (it == index_of.end())
      throw UserError("/" + std::string(kHistoryGroup) + "/rolling_pairs: unknown particle id " +
                      std::to_string(code));
    return it->second;
  };
  const std::vector<std::int64_t>& codes = pairs->second.integer;
  const std::vector<double>& m = moments->second.real;
  std::vector<std::pair<std::pair<std::int32_t, std::int32_t>, Vec3>> rows(codes.size() / 2);
  for (std::size_t r = 0; r < rows.size(); ++r)
    rows[r] = {{index(codes[2 * r]), index(codes[2 * r + 1])},
               Vec3(m[3 * r], m[3 * r + 1], m[3 * r + 2])};
  std::sort(rows.begin(), rows.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [pair, moment] : rows) {
    history_pairs_.push_back(pair);
    rolling_moment_.push_back(moment);
  }
}

void ContactEngine::save_history(Scene& scene) const {
  if (rolling_ == contact_parts::PartId::no_rolling) {
    scene.state.erase(kHistoryGroup);
    return;
  }
  StateArray pairs, moments;
  pairs.columns = 2, moments.columns = 3;
  // From the history's own pairs (those of the list since its last build; the list itself
  // may have lost contacts since, to the plates' glue). A contact that does not touch holds
  // no moment, and one that holds none needs no row: it is read back as zero.
  const auto& id = scene.particles.id;
  for (std::size_t k = 0; k < history_pairs_.size(); ++k) {
    const Vec3& m = rolling_moment_[k];
    if (m == Vec3::Zero()) continue;
    const auto [i, j] = history_pairs_[k];
    pairs.integer.push_back(id[static_cast<std::size_t>(i)]);
    pairs.integer.push_back(j < 0 ? j : id[static_cast<std::size_t>(j)]);
    moments.real.insert(moments.real.end(), m.data(), m.data() + 3);
  }
  StateGroup& g = scene.state[kHistoryGroup];
  g["rolling_pairs"] = std::move(pairs);
  g["rolling_moment"] = std::move(moments);
}

void ContactEngine::carry_history() {
  std::vector<Vec3> next(pairs_.size(), Vec3::Zero());
  std::size_t old = 0;
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    while (old < history_pairs_.size() && history_pairs_[old] < pairs_[k])
      ++old;
    if (old < history_pairs_.size() && history_pairs_[old] == pairs_[k])
      next[k] = rolling_moment_[old];
  }
  rolling_moment_.swap(next);
  history_pairs_ = pairs_;
}

void ContactEngine::rolling_resistance(Scene& scene) {
  using L = simd::Scalar;
  using W = simd::V3<L>;
  using Rolling = contact_parts::ElasticPlasticRolling;
  const auto lanes = [](const Vec3& v) { return W{v.x(), v.y(), v.z()}; };
  const ContactLawParams& law = params_.law;
  const double dt = scene.clock.dt;
  auto& torque = scene.particles.torque;
  auto& contacts = scene.contacts;
  // In list order on one thread: each particle's torque sums in the same order whatever
  // the thread count.
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    const Contact& c = contacts[k];
    Vec3& moment = rolling_moment_[k];
    if (!c.touching()) { // lost, or never touched: no moment, no history
      moment.setZero();
      continue;
    }
    const ContactBody& bi = bodies_[c.i];
    const bool plate = c.j < 0; // a plate acts as a sphere of i's radius that does not spin
    const double ri = bi.radius, rj = plate ? ri : bodies_[c.j].radius;
    const Vec3 relative_spin = (plate ? Vec3::Zero() : bodies_[c.j].spin()) - bi.spin();
    const double kr = Rolling::stiffness<L>(law.rolling_stiffness_factor,
                                            law.stiffness_ratio * normal_stiffness_[k], ri, rj);
    const double cap = law.rolling_friction_coefficient * std::min(ri, rj) * c.normal_force;
    const W m =
        Rolling::step<L>(lanes(moment), lanes(c.normal), lanes(relative_spin), kr, dt, cap).moment;
    moment = Vec3(m.x, m.y, m.z);
    torque[c.i] -= moment;
    if (!plate) torque[c.j] += moment;
  }
}

bool ContactEngine::use_direct_path(bool on) {
  direct_ = on && simd::supports(simd::Lanes::avx2);
  return direct_;
}

void ContactEngine::set_friction_angle(double rad) {
  params_.law.friction_angle_rad = rad;
  tan_phi_ = params_.law.tan_friction();
}

namespace {
double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
} // namespace

void ContactEngine::keep_list(Scene& scene) {
  // The displacement check runs inside forces' first loop, which reads the positions
  // anyway; here only what needs no pass over the particles.
  const double t0 = now();
  if (!search_.built_for(scene) || scene.contacts.size() != pairs_.size()) rebuild(scene);
  timings_.neighbour_search += now() - t0;
}

void ContactEngine::rebuild(Scene& scene) {
  search_.build(scene, pairs_);
  // The arrays sized by the list keep their memory from one rebuild to the next, with room
  // for a list that grows: fresh pages for the 2.6 MB of contacts cost more than the
  // rest of the rebuild (paper shear).
  const std::size_t m = pairs_.size();
  auto room = [m](auto& v) {
    if (v.capacity() < m) v.reserve(m + m / 4);
  };
  room(spare_contacts_), room(results_), room(normal_stiffness_), room(gather_contacts_);
  // Carry the history of every pair that was already in the list (both lists sorted).
  std::vector<Contact>& next = spare_contacts_;
  next.resize(m);
  std::size_t old = 0;
  const auto& prev = scene.contacts;
  for (std::size_t k = 0; k < m; ++k) {
    const auto key = pairs_[k];
    while (old < prev.size() && std::make_pair(prev[old].i, prev[old].j) < key)
      ++old;
    if (old < prev.size() && prev[old].i == key.first && prev[old].j == key.second)
      next[k] = prev[old];
    else
      next[k] = Contact{key.first, key.second};
  }
  scene.contacts.swap(next); // the old list becomes the spare
  if (rolling_ != contact_parts::PartId::no_rolling) carry_history();
  results_.assign(m, ForceTorque{});
  deferred_team_ = 0;
  const auto& radius = scene.particles.radius;
  const double E = params_.law.contact_modulus;
  normal_stiffness_.resize(m);
  for (std::size_t k = 0; k < m; ++k) {
    const double ri = radius[pairs_[k].first];
    normal_stiffness_[k] =
        normal_stiffness(E, ri, pairs_[k].second >= 0 ? radius[pairs_[k].second] : ri);
  }

  // Contacts are sorted by i: first_contact_[i] .. first_contact_[i + 1] are i's own.
  const std::size_t n = scene.particles.size();
  first_contact_.assign(n + 1, 0);
  gather_offsets_.assign(n + 1, 0);
  plate_contacts_.clear();
  for (std::size_t k = 0; k < m; ++k) {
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
  // Per particle j its contacts (i, j) in list order.
  gather_contacts_.resize(gather_offsets_[n]);
  std::vector<std::int32_t> fill(gather_offsets_.begin(), gather_offsets_.end() - 1);
  for (std::size_t k = 0; k < m; ++k)
    if (pairs_[k].second >= 0)
      gather_contacts_[fill[pairs_[k].second]++] = static_cast<std::int32_t>(k);
}

std::ptrdiff_t ContactEngine::range_start(int t, int threads) const {
  // Ranges of equal contact counts (the work), cut at particle boundaries; the last range
  // runs to n whatever contacts its tail particles have.
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(first_contact_.size()) - 1;
  if (t == threads) return n;
  const std::int64_t target = static_cast<std::int64_t>(first_contact_[n]) * t / threads;
  return std::lower_bound(first_contact_.begin(), first_contact_.begin() + n, target) -
         first_contact_.begin();
}

void ContactEngine::plan_deferred(int threads) {
  const std::size_t n = first_contact_.empty() ? 0 : first_contact_.size() - 1;
  std::vector<std::ptrdiff_t> starts(static_cast<std::size_t>(threads) + 1);
  for (int t = 0; t <= threads; ++t)
    starts[t] = range_start(t, threads);
  const auto owner = [&](std::int32_t i) {
    return std::upper_bound(starts.begin(), starts.end(), i) - starts.begin();
  };
  deferred_.assign(n, 0);
  for (std::size_t j = 0; j < n; ++j) {
    const std::int32_t begin = gather_offsets_[j], end = gather_offsets_[j + 1];
    if (begin == end) continue;
    // Contributors are in list order, so by increasing i: the first and the last decide.
    deferred_[j] = owner(pairs_[gather_contacts_[begin]].first) !=
                   owner(pairs_[gather_contacts_[end - 1]].first);
  }
  deferred_team_ = threads;
}

void ContactEngine::law_on_range(Scene& scene, std::ptrdiff_t i_begin, std::ptrdiff_t i_end) {
  auto& contacts = scene.contacts;
  const double ratio = params_.law.stiffness_ratio;
  const double dt = scene.clock.dt;
  const double tan_phi = tan_phi_;
  const Vec3 inverse_size = scene.cell.inverse_size(), cell_size = scene.cell.size;
  ContactBatch batch;
  // Batched contacts in list order: a lane of batch, or −1 − (slot in plate_result).
  std::int32_t order_k[ContactBatch::capacity], order_lane[ContactBatch::capacity];
  int order_size = 0;
  struct PlateResult {
    Vec3 force, arm_moment;
  } plate_result[ContactBatch::capacity];
  int plate_size = 0;
  auto flush = [&] {
    batch.pad();
    update_contact_batch(batch, ratio, tan_phi, dt);
    for (int e = 0; e < order_size; ++e) {
      const std::int32_t k = order_k[e];
      Contact& c = contacts[k];
      ForceTorque& reaction = reactions_[c.i];
      const int l = order_lane[e];
      if (l < 0) {
        const PlateResult& r = plate_result[-1 - l];
        reaction.force -= r.force;
        reaction.torque -= r.arm_moment;
        continue;
      }
      c.normal = Vec3(batch.nx[l], batch.ny[l], batch.nz[l]);
      c.normal_force = batch.fn[l];
      c.shear_force = Vec3(batch.sx[l], batch.sy[l], batch.sz[l]);
      const Vec3 force(batch.fx[l], batch.fy[l], batch.fz[l]);
      reaction.force -= force;
      reaction.torque -= Vec3(batch.mix[l], batch.miy[l], batch.miz[l]);
      const Vec3 torque(batch.tjx[l], batch.tjy[l], batch.tjz[l]);
      if (!deferred_[c.j]) {
        ForceTorque& action = actions_[c.j];
        action.force += force;
        action.torque += torque;
      } else
        results_[k] = {force, torque};
    }
    batch.size = order_size = plate_size = 0;
  };

  // One candidate into the batch (a touching particle pair) or through the one-contact law
  // (a plate contact).
  auto stage = [&](std::int32_t k) {
    Contact& c = contacts[k];
    const int i = c.i;
    const ContactBody& bi = bodies_[i];
    const double ri = bi.radius;
    const Vec3 xi(bi.x, bi.y, bi.z), vi = bi.velocity(), wi = bi.spin();
    if (c.j >= 0) {
      const int j = c.j;
      const ContactBody& bj = bodies_[j];
      const double rj = bj.radius;
      // Cell::shortest component by component: through a Vec3 temporary GCC stores x and
      // z separately and reloads them as a pair, a store-forwarding stall per pair.
      double dx = bj.x - xi.x(), dz = bj.z - xi.z();
      const double dy = bj.y - xi.y();
      dx -= cell_size.x() * std::nearbyint(dx * inverse_size.x());
      dz -= cell_size.z() * std::nearbyint(dz * inverse_size.z());
      const double dist2 = (dx * dx + dy * dy) + dz * dz; // Eigen's squaredNorm order
      const double reach = ri + rj;
      const bool touch = dist2 < reach * reach;
      // Contact lost: no force, no history (new pairs start at 0). Rare, so a branch;
      // `&` keeps the touching test itself out of it.
      if (!touch & c.touching()) {
        c = Contact{c.i, c.j};
        results_[k] = ForceTorque{};
      }
      // Branch-free compaction: the pair fills the next lane whether it touches or not,
      // and only a touching pair keeps it (about a third of the candidates do not touch,
      // in no order a branch predictor could learn).
      const int l = batch.size;
      batch.dx[l] = dx, batch.dy[l] = dy, batch.dz[l] = dz;
      batch.dist2[l] = dist2;
      batch.reach[l] = reach;
      batch.ri[l] = ri, batch.rj[l] = rj;
      batch.kn[l] = normal_stiffness_[k];
      const Vec3 dv = bj.velocity() - vi, wj = bj.spin();
      batch.dvx[l] = dv.x(), batch.dvy[l] = dv.y(), batch.dvz[l] = dv.z();
      batch.wix[l] = wi.x(), batch.wiy[l] = wi.y(), batch.wiz[l] = wi.z();
      batch.wjx[l] = wj.x(), batch.wjy[l] = wj.y(), batch.wjz[l] = wj.z();
      batch.onx[l] = c.normal.x(), batch.ony[l] = c.normal.y(), batch.onz[l] = c.normal.z();
      batch.osx[l] = c.shear_force.x(), batch.osy[l] = c.shear_force.y(),
      batch.osz[l] = c.shear_force.z();
      order_k[order_size] = k;
      order_lane[order_size] = l;
      batch.size += touch;
      order_size += touch;
    } else {
      const int plate = c.j == kBottomPlateIndex ? kBottom : kTop;
      const double face = scene.plates[plate].position.y();
      const double gap = plate == kBottom ? xi.y() - face : face - xi.y();
      if (gap >= ri) {
        if (c.touching()) {
          c = Contact{c.i, c.j};
          results_[k] = ForceTorque{};
        }
        return;
      }
      ContactKinematics kin;
      kin.overlap = ri - gap;
      kin.normal = Vec3(0, plate == kBottom ? -1.0 : 1.0, 0);
      const double arm_i = ri - 0.5 * kin.overlap;
      const double arm_j = 0;
      kin.relative_velocity = scene.plates[plate].velocity - vi - arm_i * wi.cross(kin.normal);
      kin.spin_sum = wi;
      const ContactResult res = update_contact(c, kin, normal_stiffness_[k], ratio, tan_phi, dt);
      ForceTorque& r = results_[k];
      r.force = res.force;
      r.torque = -arm_j * res.moment_dir;
      plate_result[plate_size] = {res.force, arm_i * res.moment_dir};
      order_k[order_size] = k;
      order_lane[order_size++] = -1 - plate_size++;
    }
    // Lanes and plate slots together never exceed the capacity.
    if (order_size == ContactBatch::capacity) flush();
  };
  const DirectContactArgs direct{contacts.data(),
                                 bodies_.data(),
                                 params_.law.contact_modulus,
                                 reactions_.data(),
                                 actions_.data(),
                                 results_.data(),
                                 deferred_.data(),
                                 cell_size.x(),
                                 cell_size.z(),
                                 inverse_size.x(),
                                 inverse_size.z(),
                                 ratio,
                                 tan_phi,
                                 dt};
  const std::int32_t k_end = first_contact_[i_end];
  std::int32_t k = first_contact_[i_begin];
  while (k < k_end) {
    // The direct path as far as it goes; the four candidates where it stops (a plate
    // contact among them), or the tail, through the batch, flushed before the direct path
    // resumes so that every sum keeps the list's order.
    if (direct_) k = law_direct_avx2(direct, k, k_end);
    const std::int32_t stop = direct_ ? std::min(k + 4, k_end) : k_end;
    for (; k < stop; ++k)
      stage(k);
    flush();
  }
}

void ContactEngine::sum_per_particle(Scene& scene, bool set) {
  auto& P = scene.particles;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(P.size());
  // Pass 2, per particle j: the reactions of its own contacts (j, ·), then the actions
  // of its contacts (i < j, j), each sum in list order: for a deferred particle summed
  // here from results_ (pairs that do not touch hold zero results, so they add nothing
  // and need no test; adding a +0 leaves a sum unchanged), for the others formed by
  // pass 1.
  // The arrays as local pointers: Eigen's vector stores may alias anything, and the
  // compiler would otherwise reload every member's data pointer after each of them.
  Vec3* const forces = P.force.data();
  Vec3* const torques = P.torque.data();
  ForceTorque* const reactions = reactions_.data();
  ForceTorque* const actions = actions_.data();
  const ForceTorque* const results = results_.data();
  const std::uint8_t* const deferred = deferred_.data();
  const std::int32_t* const offsets = gather_offsets_.data();
  const std::int32_t* const contributors = gather_contacts_.data();
  // Each thread its own share (which thread sums a particle changes nothing), four
  // particles at a time where the processor has AVX2 and none of them is deferred.
  const int threads = omp_get_num_threads(), thread = omp_get_thread_num();
  const std::ptrdiff_t end = even_share_start(n, thread + 1, threads);
  const ParticleSumArgs four{forces, torques, reactions, actions, deferred, set};
  for (std::ptrdiff_t j = even_share_start(n, thread, threads); j < end; ++j) {
    if (direct_ && (j = sum_particles_avx2(four, j, end)) == end) break;
    Vec3& force = forces[j];
    Vec3& torque = torques[j];
    const ForceTorque reaction = reactions[j], action = actions[j];
    reactions[j] = actions[j] = ForceTorque{}; // zero for the next step's pass 1
    if (set) {
      force = reaction.force;
      torque = reaction.torque;
    } else {
      force += reaction.force;
      torque += reaction.torque;
    }
    if (!deferred[j]) {
      force += action.force;
      torque += action.torque;
      continue;
    }
    Vec3 f = Vec3::Zero(), t = Vec3::Zero();
    for (std::int32_t e = offsets[j]; e < offsets[j + 1]; ++e) {
      const ForceTorque& r = results[contributors[e]];
      f += r.force;
      t += r.torque;
    }
    force += f;
    torque += t;
  }
}

void ContactEngine::forces(Scene& scene, bool set) {
  double t0 = now();
  auto& P = scene.particles;
  auto& contacts = scene.contacts;
  const Vec3 inverse_size = scene.cell.inverse_size(), cell_size = scene.cell.size;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(P.size());

  // One parallel region per step: the copy of the bodies with the list's displacement
  // check; pass 1, per thread over a fixed range of particles i and their own contacts
  // (i, j > i) in list order: the law, the reaction on i summed in list order
  // (reactions_), the action on j summed (actions_) or stored for pass 2; pass 2, per
  // particle. The touching particle pairs go through the law in batches (see
  // ContactBatch); plate contacts, few, one at a time. Each particle's sums are formed in
  // the same order whatever the range it falls in, so the thread count changes nothing.
  // When the check asks for a rebuild, the region ends there, the list is rebuilt and the
  // region runs again without the check.
  const int team = n >= min_parallel_items() ? omp_get_max_threads() : 1;
  bodies_.resize(P.size());
  reactions_.resize(P.size());
  actions_.resize(P.size());
  std::array<double, 2>* const largest = search_.displacement_scratch(team);
  bool check_list = true, rebuild_needed = false;
  double t1 = 0;
  for (;;) {
    rebuild_needed = false;
#pragma omp parallel num_threads(team)
    {
      const int threads = omp_get_num_threads();
      double first = 0, second = 0; // squared displacements since the list's build
      // Each thread its own share of the particles, four at a time where the processor
      // has AVX2 (the same values), the rest one by one. Which thread copies a particle
      // changes nothing: the two largest displacements are merged across threads.
      const int thread = omp_get_thread_num();
      const std::ptrdiff_t end = even_share_start(n, thread + 1, threads);
      std::ptrdiff_t p = even_share_start(n, thread, threads);
      if (direct_) {
        const BodyCopyArgs copy{P.position.data(),
                                P.velocity.data(),
                                P.angular_velocity.data(),
                                P.radius.data(),
                                check_list ? search_.reference_positions() : nullptr,
                                bodies_.data(),
                                cell_size.x(),
                                cell_size.z(),
                                inverse_size.x(),
                                inverse_size.z()};
        p = copy_bodies_avx2(copy, p, end, n, first, second);
      }
      for (; p < end; ++p) {
        const Vec3& x = P.position[p];
        const Vec3 &v = P.velocity[p], &w = P.angular_velocity[p];
        bodies_[p] = {x.x(), x.y(), x.z(), P.radius[p], v.x(), v.y(), v.z(), w.x(), w.y(), w.z()};
        if (check_list)
          NeighbourSearch::keep_two_largest(search_.displacement2(p, x, inverse_size, cell_size),
                                            first, second);
      }
      if (check_list) largest[thread] = {first, second};
      // Read before the barrier: past it, the planning thread may change it.
      const bool plan = deferred_team_ != threads;
#pragma omp barrier
      // The deferred particles for the team that actually runs (after each rebuild).
      if (plan) {
#pragma omp single
        plan_deferred(threads);
      }
      // Every thread takes the same decision from the same displacements, which saves a
      // barrier per step.
      const bool rebuild = check_list && search_.exceeds_skin(largest, threads, scene);
      if (thread == 0) rebuild_needed = rebuild;
      if (!rebuild) {
        law_on_range(scene, range_start(thread, threads), range_start(thread + 1, threads));
#pragma omp barrier
#pragma omp masked
        t1 = now();
        sum_per_particle(scene, set);
      }
    }
    if (!rebuild_needed) break;
    const double tr = now();
    rebuild(scene);
    timings_.neighbour_search += now() - tr;
    t0 += now() - tr; // the rebuild is the neighbour search's, not the law's
    check_list = false;
  }
  timings_.contact_law += t1 - t0;
  for (std::size_t p = 0; p < plate_contacts_.size(); ++p)
    scene.plates[contacts[plate_contacts_[p]].j == kBottomPlateIndex ? kBottom : kTop].force +=
        results_[plate_contacts_[p]].force;
  if (rolling_ != contact_parts::PartId::no_rolling) rolling_resistance(scene);
  timings_.gather += now() - t1;
}

} // namespace gouge
