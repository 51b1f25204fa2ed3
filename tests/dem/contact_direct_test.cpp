// The contacts effect's direct path (contact/contact_direct.hpp: four consecutive candidate
// pairs tested for touch at once, the touching ones gathered four at a time for the law,
// the bodies copied and the sums gathered four particles at a time) against its batched
// path (pairs staged one at a time, particles copied and summed one at a time): the
// contact records, positions, velocities and spins must be the same bits after every
// step, and the list rebuilt at the same steps, on one thread and on two, since the
// effect takes the direct path wherever the processor has AVX2 and results may not
// depend on the machine.
#include "core/parallel.hpp"
#include "core/simd.hpp"
#include "dem/contact_effect.hpp"
#include "dem/gravity.hpp"
#include "effects/simulation.hpp"
#include "packings.hpp"
#include "same_bits.hpp"

#include <cstdlib>
#include <cstring>
#include <gtest/gtest.h>
#include <omp.h>
#include <random>
#include <string>
#include <vector>

using namespace gouge;
using gouge::testing::same_bits;

namespace {

/// 17 × 16 × 16 = 4,352 spheres (above the default min_parallel_items, so that two threads
/// really split the work) on a lattice of spacing 2r, radii spread by ±4% so that about
/// half the neighbour pairs overlap, the plates pressed onto the end layers (plate
/// contacts in the list), and random velocities and spins fast enough that contacts form
/// and break within the run (about 0.02 r of relative motion per 100 steps).
Scene agitated_lattice() {
  const double r = 1e-4, E = 1e9;
  Scene s = pfv::testing::cubic_lattice(17, 16, 16, r, 2 * r);
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> u(-1, 1);
  auto& P = s.particles;
  for (std::size_t p = 0; p < P.size(); ++p) {
    P.radius[p] = r * (1 + 0.04 * u(rng));
    P.mass[p] = 2600.0 * 4.0 / 3.0 * M_PI * std::pow(P.radius[p], 3);
    P.inertia[p] = 0.4 * P.mass[p] * P.radius[p] * P.radius[p];
    P.velocity[p] = 0.5 * Vec3(u(rng), u(rng), u(rng));
    P.angular_velocity[p] = 5000 * Vec3(u(rng), u(rng), u(rng));
  }
  s.plates[kBottom].position.y() += 0.03 * r;
  s.plates[kTop].position.y() -= 0.03 * r;
  // A tenth of sqrt(m / k_n) for the lightest sphere (k_n ≈ E r).
  s.clock.dt = 0.1 * std::sqrt(P.mass[0] * 0.85 / (E * r));
  return s;
}

ContactEffectParams law() {
  ContactEffectParams p;
  p.law = {1e9, 0.25, 0.5236};
  return p;
}

struct ContactRun {
  Scene scene;
  std::unique_ptr<Simulation> sim;
  ContactEffect* contacts = nullptr;
};

ContactRun make_run(const Scene& start, bool direct) {
  ContactRun run{start, nullptr, nullptr};
  auto effect = std::make_unique<ContactEffect>(law(), run.scene);
  run.contacts = effect.get();
  run.contacts->use_direct_path(direct);
  std::vector<std::unique_ptr<Effect>> effects;
  effects.push_back(std::move(effect));
  run.sim = std::make_unique<Simulation>(run.scene, std::move(effects));
  return run;
}

} // namespace

TEST(ContactDirectPath, MatchesTheBatchedPathBitForBitOnOneAndTwoThreads) {
  if (!simd::supports(simd::Lanes::avx2)) GTEST_SKIP() << "no AVX2 on this processor";
  const Scene start = agitated_lattice();
  ASSERT_GE(static_cast<std::ptrdiff_t>(start.particles.size()), min_parallel_items());
  const int threads_before = omp_get_max_threads();
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    ContactRun direct = make_run(start, true), batched = make_run(start, false);
    ASSERT_TRUE(direct.contacts->direct_path());
    ASSERT_FALSE(batched.contacts->direct_path());
    std::size_t apart = 0, lost = 0, plate_touching = 0;
    for (int step = 0; step < 300; ++step) {
      const std::vector<Contact> before = direct.scene.contacts;
      direct.sim->step();
      batched.sim->step();
      const auto& D = direct.scene.particles;
      const auto& B = batched.scene.particles;
      ASSERT_TRUE(same_bits(direct.scene.contacts, batched.scene.contacts))
          << threads << " threads, step " << step;
      ASSERT_TRUE(same_bits(D.position, B.position)) << threads << " threads, step " << step;
      ASSERT_TRUE(same_bits(D.velocity, B.velocity)) << threads << " threads, step " << step;
      ASSERT_TRUE(same_bits(D.angular_velocity, B.angular_velocity))
          << threads << " threads, step " << step;
      // The same displacements decide the rebuilds (a late one could miss a contact and
      // still leave the bits equal for a while).
      ASSERT_EQ(direct.contacts->neighbour_builds(), batched.contacts->neighbour_builds())
          << threads << " threads, step " << step;
      // Coverage of the cases the two paths treat differently: candidates that do not
      // touch, pairs that let go in this step (the same pair at the same place in the
      // list before the step, so a rebuild in between does not count), plate contacts.
      for (std::size_t k = 0; k < direct.scene.contacts.size(); ++k) {
        const Contact& c = direct.scene.contacts[k];
        apart += !c.touching();
        plate_touching += c.touching() && c.with_plate();
        lost += k < before.size() && before[k].i == c.i && before[k].j == c.j &&
                before[k].touching() && !c.touching();
      }
    }
    // Plate contacts take the batched path inside a direct run. Rebuilds after the first
    // build, so that the displacement check decided something.
    EXPECT_GT(direct.contacts->neighbour_builds(), 2);
    EXPECT_GT(apart, 0u);
    EXPECT_GT(lost, 0u);
    EXPECT_GT(plate_touching, 0u);
  }
  omp_set_num_threads(threads_before);
}

namespace {

/// An effect at the forces point that adds nothing: listed first, it makes the step loop
/// zero the forces itself (Effect::set_forces' default) before the contacts add theirs.
class NoForce final : public Effect {
public:
  std::string_view name() const override { return "no force"; }
  unsigned hooks() const override { return kForces; }
};

/// Effects in the order given by `names` ("none", "gravity", "contacts").
std::unique_ptr<Simulation> make_listed(Scene& scene, const std::vector<std::string>& names,
                                        bool direct) {
  std::vector<std::unique_ptr<Effect>> effects;
  for (const auto& n : names) {
    if (n == "none") effects.push_back(std::make_unique<NoForce>());
    if (n == "gravity") effects.push_back(std::make_unique<Gravity>(GravityParams{}));
    if (n == "contacts") {
      auto c = std::make_unique<ContactEffect>(law(), scene);
      c->use_direct_path(direct);
      effects.push_back(std::move(c));
    }
  }
  return std::make_unique<Simulation>(scene, std::move(effects));
}

} // namespace

// The contacts effect, first at the forces point, sets the particles' forces to its sums
// instead of the step loop zeroing them and the effect adding (ContactEffect::set_forces):
// the bits must be those of zeroing then adding, on both paths and thread counts. And
// when another effect adds forces before it, the contacts must add to them, not set them
// (gravity's weight must still be in the force).
TEST(ContactForces, SetWhenFirstTheSameBitsAsAddedToZero) {
  const Scene start = agitated_lattice();
  const int threads_before = omp_get_max_threads();
  for (int threads : {1, 2})
    for (bool direct : {true, false}) {
      if (direct && !simd::supports(simd::Lanes::avx2)) continue;
      omp_set_num_threads(threads);
      const std::vector<std::vector<std::string>> orders[] = {
          {{"contacts"}, {"none", "contacts"}},
          {{"gravity", "contacts"}, {"none", "gravity", "contacts"}}};
      for (const auto& pair : orders) {
        Scene a = start, b = start;
        auto sa = make_listed(a, pair[0], direct), sb = make_listed(b, pair[1], direct);
        for (int step = 0; step < 50; ++step) {
          sa->step();
          sb->step();
          ASSERT_TRUE(same_bits(a.particles.force, b.particles.force))
              << pair[0].front() << " first, " << threads << " threads, direct " << direct
              << ", step " << step;
          ASSERT_TRUE(same_bits(a.particles.torque, b.particles.torque));
          ASSERT_TRUE(same_bits(a.particles.position, b.particles.position));
        }
      }
      // Gravity listed first: its m g must survive the contacts (they add, not set). One
      // step from the same state, so the contact forces differ only by rounding (~1e-17 N
      // on forces of ~0.1 N), far below a thousandth of m g (~1e-10 N).
      Scene g = start, c = start;
      make_listed(g, {"gravity", "contacts"}, direct)->step();
      make_listed(c, {"contacts"}, direct)->step();
      const Vec3 acceleration = GravityParams{}.acceleration;
      for (std::size_t p = 0; p < start.particles.size(); ++p) {
        const Vec3 weight = start.particles.mass[p] * acceleration;
        ASSERT_LT((g.particles.force[p] - c.particles.force[p] - weight).norm(),
                  1e-3 * weight.norm())
            << "particle " << p << ", " << threads << " threads, direct " << direct;
      }
    }
  omp_set_num_threads(threads_before);
}
