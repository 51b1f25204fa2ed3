// The "contacts" effect: neighbour list upkeep, the linear Coulomb law on every
// candidate pair (particle-particle and particle-plate), and a deterministic
// gather of the contact forces per particle and per plate.
#pragma once

#include "dem/linear_coulomb_contact.hpp"
#include "dem/neighbour_search.hpp"
#include "effects/effect.hpp"

#include <vector>

namespace gouge {

struct ContactEffectParams {
  ContactLawParams law;
  double skin_factor = 0.15; ///< Verlet skin as a fraction of the smallest radius
};

/// Wall time spent in each part of the effect (s), for benchmarks.
struct ContactTimings {
  double neighbour_search = 0; ///< checks and rebuilds of the Verlet list
  double contact_law = 0;      ///< the law on every candidate pair
  double gather = 0;           ///< sums per particle and per plate
};

class ContactEffect final : public Effect {
public:
  ContactEffect(const ContactEffectParams& params, const Scene& scene);
  std::string_view name() const override { return "contacts"; }
  unsigned hooks() const override { return kBeforeForces | kForces; }
  void before_forces(Scene& scene) override;
  void add_forces(Scene& scene) override;

  const ContactLawParams& law() const { return params_.law; }
  double tan_friction() const { return tan_phi_; }
  void set_friction_angle(double rad);
  std::int64_t neighbour_builds() const { return search_.builds(); }
  const ContactTimings& timings() const { return timings_; }
  void reset_timings() { timings_ = {}; }

private:
  void rebuild(Scene& scene);

  ContactEffectParams params_;
  double tan_phi_;
  NeighbourSearch search_;
  std::vector<std::pair<std::int32_t, std::int32_t>> pairs_;
  /// What a contact does to its second body (particle j or the plate), per contact.
  struct JSideResult {
    Vec3 force = Vec3::Zero();  ///< N
    Vec3 torque = Vec3::Zero(); ///< N m (zero for a plate)
  };
  /// Per contact k, in list order: pass 1 writes them in sequence.
  std::vector<JSideResult> results_;
  /// Particle j's contacts (i, j) in list order, at gather_offsets_[j] ..
  /// gather_offsets_[j + 1]: pass 2 reads results_ through them.
  std::vector<std::int32_t> gather_contacts_;
  /// Per particle, what the law reads of it, copied once per step: partner j's data in two
  /// adjacent cache lines instead of four scattered arrays.
  struct BodyState {
    double x, y, z, radius; ///< m
    Vec3 velocity;          ///< m/s
    Vec3 spin;              ///< rad/s
  };
  std::vector<BodyState> bodies_;
  /// Per particle i, the sum of the reactions −F of its own contacts (i, ·) in list order,
  /// from zero: pass 1 forms them as the batches come back, pass 2 adds them.
  struct Reaction {
    Vec3 force = Vec3::Zero();  ///< N
    Vec3 torque = Vec3::Zero(); ///< N m
  };
  std::vector<Reaction> reactions_;
  /// Per candidate pair, k_n (N/m): fixed by the radii, so computed at each rebuild.
  std::vector<double> normal_stiffness_;
  std::vector<std::int32_t> first_contact_; ///< per particle i, its contacts (i, ·)
  /// Per particle j, where its particle contacts (i, j) start in results_.
  std::vector<std::int32_t> gather_offsets_;
  std::vector<std::int32_t> plate_contacts_;
  ContactTimings timings_;
};

} // namespace gouge
