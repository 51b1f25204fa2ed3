// The batched contact law (contact/contact_batch.hpp) against the one-contact law
// (update_contact) on random contacts: every lane must give the very same bits, on the SSE2
// path and on the AVX2 path, since the contact effect uses whichever the processor has and
// results may not depend on the machine.
#include "contact/contact_batch.hpp"
#include "dem/linear_coulomb_contact.hpp"

#include <gtest/gtest.h>
#include <random>

using namespace gouge;

namespace {
struct Case {
  Vec3 d, dv, wi, wj;
  double ri, rj, kn;
  Contact stored;
};

/// Contacts with random geometry and motion: new ones (no history), touching ones with a
/// stored frame and shear force, some of them far past the Coulomb cap (so they slide).
std::vector<Case> random_cases(int count) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-1, 1), radius(0.5e-3, 1e-3);
  std::vector<Case> out;
  for (int k = 0; k < count; ++k) {
    Case c;
    c.ri = radius(rng);
    c.rj = radius(rng);
    const Vec3 dir = Vec3(u(rng), u(rng), u(rng)).normalized();
    c.d = (c.ri + c.rj) * (1 - 1e-3 * (0.01 + std::abs(u(rng)))) * dir; // overlapping
    c.dv = 0.05 * Vec3(u(rng), u(rng), u(rng));
    c.wi = 50 * Vec3(u(rng), u(rng), u(rng));
    c.wj = 50 * Vec3(u(rng), u(rng), u(rng));
    c.kn = normal_stiffness(1e9, c.ri, c.rj);
    if (k % 3 != 0) {
      c.stored.normal_force = 1; // touched at the last step: it holds a history
      c.stored.normal = (dir + 1e-3 * Vec3(u(rng), u(rng), u(rng))).normalized();
      const Vec3 t = c.stored.normal.cross(Vec3(u(rng), u(rng), u(rng))).normalized();
      c.stored.shear_force = (k % 3 == 1 ? 10.0 : 1e4) * std::abs(u(rng)) * t;
    }
    out.push_back(c);
  }
  return out;
}

/// The effect's kinematics of a particle contact and the one-contact law.
struct Expected {
  Contact after;
  Vec3 force_on_j, arm_moment_i, torque_j;
};
Expected one_contact(const Case& c, double ratio, double tan_phi, double dt) {
  ContactKinematics kin;
  const double dist = std::sqrt(c.d.squaredNorm());
  kin.overlap = (c.ri + c.rj) - dist;
  kin.normal = (1 / dist) * c.d;
  const double arm_i = c.ri - 0.5 * kin.overlap, arm_j = c.rj - 0.5 * kin.overlap;
  kin.relative_velocity = c.dv - (arm_j * c.wj + arm_i * c.wi).cross(kin.normal);
  kin.spin_sum = c.wi + c.wj;
  Expected e;
  e.after = c.stored;
  const ContactResult r = update_contact(e.after, kin, c.kn, ratio, tan_phi, dt);
  e.force_on_j = r.force;
  e.arm_moment_i = arm_i * r.moment_dir;
  e.torque_j = -arm_j * r.moment_dir;
  return e;
}

void fill_lane(ContactBatch& b, int l, const Case& c) {
  b.dx[l] = c.d.x(), b.dy[l] = c.d.y(), b.dz[l] = c.d.z();
  b.dist2[l] = c.d.squaredNorm();
  b.reach[l] = c.ri + c.rj;
  b.ri[l] = c.ri, b.rj[l] = c.rj, b.kn[l] = c.kn;
  b.dvx[l] = c.dv.x(), b.dvy[l] = c.dv.y(), b.dvz[l] = c.dv.z();
  b.wix[l] = c.wi.x(), b.wiy[l] = c.wi.y(), b.wiz[l] = c.wi.z();
  b.wjx[l] = c.wj.x(), b.wjy[l] = c.wj.y(), b.wjz[l] = c.wj.z();
  const Contact& s = c.stored;
  b.onx[l] = s.normal.x(), b.ony[l] = s.normal.y(), b.onz[l] = s.normal.z();
  b.osx[l] = s.shear_force.x(), b.osy[l] = s.shear_force.y(), b.osz[l] = s.shear_force.z();
}

// Exact equality: the batch promises the scalar operations in the scalar order.
void expect_same(const Vec3& batch, const Vec3& scalar, const char* what, int k) {
  EXPECT_EQ(batch.x(), scalar.x()) << what << " x, contact " << k;
  EXPECT_EQ(batch.y(), scalar.y()) << what << " y, contact " << k;
  EXPECT_EQ(batch.z(), scalar.z()) << what << " z, contact " << k;
}

void check_lanes(ContactLanes lanes) {
  const double ratio = 0.25, tan_phi = std::tan(0.5236), dt = 2.7e-8;
  const auto cases = random_cases(301); // not a multiple of the lane count: padded lanes
  int sliding = 0;
  for (std::size_t first = 0; first < cases.size(); first += ContactBatch::capacity) {
    ContactBatch b;
    for (std::size_t k = first; k < std::min(cases.size(), first + ContactBatch::capacity); ++k)
      fill_lane(b, b.size++, cases[k]);
    const int used = b.size;
    b.pad();
    ASSERT_EQ(b.size % ContactBatch::kLaneGroup, 0);
    update_contact_batch(lanes, b, ratio, tan_phi, dt);
    for (int l = 0; l < used; ++l) {
      const int k = static_cast<int>(first) + l;
      const Expected e = one_contact(cases[k], ratio, tan_phi, dt);
      sliding += is_sliding(e.after, tan_phi);
      expect_same({b.nx[l], b.ny[l], b.nz[l]}, e.after.normal, "normal", k);
      EXPECT_EQ(b.fn[l], e.after.normal_force) << "normal force, contact " << k;
      expect_same({b.sx[l], b.sy[l], b.sz[l]}, e.after.shear_force, "shear force", k);
      expect_same({b.fx[l], b.fy[l], b.fz[l]}, e.force_on_j, "force on j", k);
      expect_same({b.mix[l], b.miy[l], b.miz[l]}, e.arm_moment_i, "moment on i", k);
      expect_same({b.tjx[l], b.tjy[l], b.tjz[l]}, e.torque_j, "torque on j", k);
    }
  }
  // The cases must exercise both branches of the Coulomb cap.
  EXPECT_GT(sliding, 30);
  EXPECT_LT(sliding, 270);
}
} // namespace

TEST(ContactBatch, Sse2LanesMatchTheOneContactLawBitForBit) {
  check_lanes(ContactLanes::sse2);
}

TEST(ContactBatch, Avx2LanesMatchTheOneContactLawBitForBit) {
  if (!simd::supports(ContactLanes::avx2)) GTEST_SKIP() << "no AVX2 on this processor";
  check_lanes(ContactLanes::avx2);
}

TEST(ContactBatch, Avx512LanesMatchTheOneContactLawBitForBit) {
  if (!simd::supports(ContactLanes::avx512)) GTEST_SKIP() << "no AVX-512 on this processor";
  check_lanes(ContactLanes::avx512);
}
