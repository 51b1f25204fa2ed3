// The contact engine: neighbour list upkeep, the contact law (its parts, contact_law.hpp)
// on every candidate pair (particle-particle and particle-plate) through the batched or
// the direct path, the threading, and a deterministic gather of the contact forces per
// particle and per plate. The "contacts" effect (dem/contact_effect.hpp) calls it.
#pragma once

#include "contact/contact_direct.hpp"
#include "contact/contact_parts.hpp"
#include "dem/linear_coulomb_contact.hpp"
#include "dem/neighbour_search.hpp"

#include <cstdint>
#include <vector>

namespace gouge {

struct ContactEffectParams {
  ContactLawParams law;
  double skin_factor = 0.15; ///< Verlet skin as a fraction of the smallest radius
};

/// Wall time spent in each part of the effect (s), for benchmarks.
struct ContactTimings {
  double neighbour_search = 0; ///< rebuilds of the Verlet list (its check is in contact_law)
  double contact_law = 0;      ///< the bodies' copy with the list's check, the law on every pair
  double gather = 0;           ///< sums per particle and per plate
};

class ContactEngine {
public:
  ContactEngine(const ContactEffectParams& params, const Scene& scene);
  /// Rebuilds the list when it no longer matches the scene (the displacement check is in
  /// forces).
  void keep_list(Scene& scene);
  /// Adds the contact forces and torques to the particles and the plates (set: sets the
  /// particles' instead of adding them; the same bits as adding them to zero, since a sum
  /// formed from +0 is never −0, and +0 + x = x for every other x).
  void forces(Scene& scene, bool set);

  const ContactLawParams& law() const { return params_.law; }
  double tan_friction() const { return tan_phi_; }
  void set_friction_angle(double rad);
  std::int64_t neighbour_builds() const { return search_.builds(); }
  /// Whether the particle pairs go through the direct path (contact_direct.hpp, four
  /// consecutive pairs read and written in place) or are staged into batches. The direct
  /// path is the default where the processor has AVX2; both give the same bits, so the
  /// switch is for tests and benchmarks. Refused (false) without AVX2.
  bool use_direct_path(bool on);
  bool direct_path() const { return direct_; }
  const ContactTimings& timings() const { return timings_; }
  void reset_timings() { timings_ = {}; }
  /// The rolling part in use (contact/contact_parts.hpp).
  contact_parts::PartId rolling_part() const { return rolling_; }
  /// Per contact of the list, its rolling moment M_r on j (N m; zero when not touching,
  /// empty without rolling resistance): a part's history beside the list.
  const std::vector<Vec3>& rolling_moments() const { return rolling_moment_; }
  /// Writes the parts' history into scene.state["contact_history"] (a row per contact
  /// that holds a moment, keyed by the pair's particle ids, j < 0 a plate), for a
  /// checkpoint; nothing without a part with history. The constructor reads it back.
  void save_history(Scene& scene) const;

private:
  void rebuild(Scene& scene);
  /// The rolling part on every touching contact, in list order: M_r updated, −M_r added
  /// to i's torque and M_r to j's. After the law, which has set the contacts' normals and
  /// normal forces for this step.
  void rolling_resistance(Scene& scene);
  /// The history of the pairs in history_pairs_ carried to the pairs of the new list.
  void carry_history();

  ContactEffectParams params_;
  double tan_phi_;
  NeighbourSearch search_;
  std::vector<std::pair<std::int32_t, std::int32_t>> pairs_;
  /// The list before the last rebuild, whose memory the next rebuild fills.
  std::vector<Contact> spare_contacts_;
  /// Per contact k, what it does to its second body (particle j or the plate), kept only
  /// for plate contacts and for the contacts of a particle whose actions come from more
  /// than one thread's range (deferred_[j]); pass 2 sums those through gather_contacts_.
  /// A pair that does not touch holds zero here.
  std::vector<ForceTorque> results_;
  /// Particle j's contacts (i, j) in list order, at gather_offsets_[j] ..
  /// gather_offsets_[j + 1].
  std::vector<std::int32_t> gather_contacts_;
  /// Per particle, what the law reads of it, copied once per step.
  std::vector<ContactBody> bodies_;
  /// Per particle i, the sum of the reactions −F of its own contacts (i, ·) in list order,
  /// from zero: pass 1 forms them as the batches come back, pass 2 adds them and leaves
  /// them zero for the next step (as actions_; both start zero, and grow with zeros).
  std::vector<ForceTorque> reactions_;
  /// Per particle j, the sum of the actions of its contacts (i < j, j) in list order, from
  /// zero, formed by pass 1 as the batches come back. Every contributor i of a particle
  /// whose deferred_ flag is clear lies in one thread's range, and a thread walks its
  /// contacts in list order, so the sum has the order of the list whatever the thread
  /// count. It replaces, for those particles, a per-contact store and a second,
  /// scattered read of it.
  std::vector<ForceTorque> actions_;
  /// Per particle j, 1 when its contributors i span two threads' ranges (for
  /// deferred_team_ threads): its actions are summed by pass 2 from results_ instead.
  std::vector<std::uint8_t> deferred_;
  int deferred_team_ = 0; ///< team size deferred_ was computed for; 0 after a rebuild
  bool direct_;           ///< see use_direct_path
  /// Per candidate pair, k_n (N/m): fixed by the radii, so computed at each rebuild (the
  /// batched path reads it; the direct path forms it from the radii it gathers).
  std::vector<double> normal_stiffness_;
  std::vector<std::int32_t> first_contact_; ///< per particle i, its contacts (i, ·)
  /// Per particle j, where its particle contacts (i, j) start in gather_contacts_.
  std::vector<std::int32_t> gather_offsets_;
  std::vector<std::int32_t> plate_contacts_;
  contact_parts::PartId rolling_;
  /// The pairs the parts' history (rolling_moment_) is in the order of: the list's, or
  /// before the first build the checkpoint's.
  std::vector<std::pair<std::int32_t, std::int32_t>> history_pairs_;
  std::vector<Vec3> rolling_moment_;
  /// Pass 1 on the particles [i_begin, i_end) and their own contacts (called by each
  /// thread of forces' region on its range, deferred_ planned for that team).
  void law_on_range(Scene& scene, std::ptrdiff_t i_begin, std::ptrdiff_t i_end);
  /// Pass 2, called by every thread of forces' region, the last thing in it: each sums
  /// its own share of the particles (no barrier of its own: the region's end is one).
  void sum_per_particle(Scene& scene, bool set);
  /// First particle of thread t's range of pass 1 among threads (t = threads gives n).
  std::ptrdiff_t range_start(int t, int threads) const;
  /// Fills deferred_ for a team of threads.
  void plan_deferred(int threads);
  ContactTimings timings_;
};

} // namespace gouge
