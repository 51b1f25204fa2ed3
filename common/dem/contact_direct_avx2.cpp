// The direct path of the contacts effect (contact_direct.hpp). This file is compiled with
// -mavx2 and without fused multiply-add (common/CMakeLists.txt), and only called when
// simd::supports(simd::Lanes::avx2).
#include "core/simd_lanes.hpp"
#include "dem/contact_batch_kernel.hpp"
#include "dem/contact_direct.hpp"

#include <cstddef>

namespace gouge {

namespace {

using L = simd::Avx2;
using V = __m256d;
using W = simd::V3<L>;

static_assert(sizeof(Contact) == 8 * sizeof(double) && alignof(Contact) == 64);
static_assert(offsetof(Contact, normal_force) == 8);
static_assert(sizeof(ForceTorque) == 6 * sizeof(double));

/// Four bodies, one per lane.
struct Bodies {
  V x, y, z, radius;
  W velocity, spin;
};

[[gnu::always_inline]] inline Bodies load_bodies(const ContactBody* bodies, std::int32_t p0,
                                                 std::int32_t p1, std::int32_t p2,
                                                 std::int32_t p3) {
  const double* q0 = &bodies[p0].x;
  const double* q1 = &bodies[p1].x;
  const double* q2 = &bodies[p2].x;
  const double* q3 = &bodies[p3].x;
  Bodies b;
  L::transpose(_mm256_loadu_pd(q0), _mm256_loadu_pd(q1), _mm256_loadu_pd(q2), _mm256_loadu_pd(q3),
               b.x, b.y, b.z, b.radius);
  L::transpose(_mm256_loadu_pd(q0 + 4), _mm256_loadu_pd(q1 + 4), _mm256_loadu_pd(q2 + 4),
               _mm256_loadu_pd(q3 + 4), b.velocity.x, b.velocity.y, b.velocity.z, b.spin.x);
  const __m128d e0 = _mm_loadu_pd(q0 + 8), e1 = _mm_loadu_pd(q1 + 8);
  const __m128d e2 = _mm_loadu_pd(q2 + 8), e3 = _mm_loadu_pd(q3 + 8);
  b.spin.y = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_unpacklo_pd(e0, e1)),
                                  _mm_unpacklo_pd(e2, e3), 1);
  b.spin.z = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_unpackhi_pd(e0, e1)),
                                  _mm_unpackhi_pd(e2, e3), 1);
  return b;
}

/// Four rows of six doubles: the first four of each from r0 … r3 (lanes' rows already
/// transposed), the last two from the lanes of e and f.
[[gnu::always_inline]] inline void store_rows(double (*rows)[8], V r0, V r1, V r2, V r3, V e, V f) {
  const V lo = _mm256_unpacklo_pd(e, f), hi = _mm256_unpackhi_pd(e, f); // e0 f0 e2 f2, e1 f1 e3 f3
  _mm256_store_pd(rows[0], r0);
  _mm256_store_pd(rows[1], r1);
  _mm256_store_pd(rows[2], r2);
  _mm256_store_pd(rows[3], r3);
  _mm_store_pd(rows[0] + 4, _mm256_castpd256_pd128(lo));
  _mm_store_pd(rows[1] + 4, _mm256_castpd256_pd128(hi));
  _mm_store_pd(rows[2] + 4, _mm256_extractf128_pd(lo, 1));
  _mm_store_pd(rows[3] + 4, _mm256_extractf128_pd(hi, 1));
}

} // namespace

std::int32_t law_direct_avx2(const DirectContactArgs& args, std::int32_t k, std::int32_t k_end) {
  // A local copy: the compiler then knows that no store of the loop changes the pointers.
  const DirectContactArgs a = args;
  const V cell_x = L::splat(a.cell_x), cell_z = L::splat(a.cell_z);
  const V inverse_x = L::splat(a.inverse_x), inverse_z = L::splat(a.inverse_z);
  const V zero = L::zero();
  constexpr int kRound = _MM_FROUND_CUR_DIRECTION | _MM_FROUND_NO_EXC; // std::nearbyint
  constexpr int kCapacity = ContactBatch::capacity;
  static_assert(kCapacity % 4 == 0);
  // Three passes over up to eight groups of four candidates: the inputs into a batch,
  // four lanes at a time; the law on the whole batch (its iterations are short and
  // independent, so the processor overlaps their long sqrt and divide chains, which one
  // long iteration per group would not let it do); the records and the sums.
  ContactBatch batch;
  alignas(32) double ij[kCapacity], touch[kCapacity];
  alignas(32) double on_i[kCapacity][8], on_j[kCapacity][8]; // rows of six, padded
  std::int32_t is[kCapacity], js[kCapacity];
  for (;;) {
    const std::int32_t k0 = k;
    int lanes = 0;
    bool stopped = false; // at a plate contact or at the tail
    while (lanes < kCapacity) {
      if (k + 4 > k_end) {
        stopped = true;
        break;
      }
      Contact* const c = a.contacts + k;
      const std::int32_t j0 = c[0].j, j1 = c[1].j, j2 = c[2].j, j3 = c[3].j;
      if ((j0 | j1 | j2 | j3) < 0) { // a plate contact among the four
        stopped = true;
        break;
      }
      const std::int32_t i0 = c[0].i, i1 = c[1].i, i2 = c[2].i, i3 = c[3].i;

      // The records: (i j, f_n, normal, F_t), two rows of four doubles each.
      const double* const r0 = reinterpret_cast<const double*>(c);
      V pair, old_fn, onx, ony, onz, osx, osy, osz;
      L::transpose(_mm256_load_pd(r0), _mm256_load_pd(r0 + 8), _mm256_load_pd(r0 + 16),
                   _mm256_load_pd(r0 + 24), pair, old_fn, onx, ony);
      L::transpose(_mm256_load_pd(r0 + 4), _mm256_load_pd(r0 + 12), _mm256_load_pd(r0 + 20),
                   _mm256_load_pd(r0 + 28), onz, osx, osy, osz);

      // Kinematics as the batched path forms them (ContactEffect::law_on_range).
      const Bodies bi = load_bodies(a.bodies, i0, i1, i2, i3);
      const Bodies bj = load_bodies(a.bodies, j0, j1, j2, j3);
      V dx = bj.x - bi.x, dz = bj.z - bi.z;
      const V dy = bj.y - bi.y;
      dx = dx - cell_x * _mm256_round_pd(dx * inverse_x, kRound);
      dz = dz - cell_z * _mm256_round_pd(dz * inverse_z, kRound);
      const V dist2 = (dx * dx + dy * dy) + dz * dz;
      const V reach = bi.radius + bj.radius;
      const V touching = _mm256_cmp_pd(dist2, reach * reach, _CMP_LT_OQ);

      // A pair that touched and no longer does holds no result (rare).
      const int lost = _mm256_movemask_pd(_mm256_andnot_pd(touching, L::greater(old_fn, zero)));
      if (lost)
        for (int l = 0; l < 4; ++l)
          if (lost >> l & 1) a.results[k + l] = ForceTorque{};

      const int l = lanes;
      L::store(batch.dx + l, dx), L::store(batch.dy + l, dy), L::store(batch.dz + l, dz);
      L::store(batch.dist2 + l, dist2);
      L::store(batch.reach + l, reach);
      L::store(batch.ri + l, bi.radius), L::store(batch.rj + l, bj.radius);
      L::store(batch.kn + l, _mm256_loadu_pd(a.normal_stiffness + k));
      const W dv = simd::sub(bj.velocity, bi.velocity);
      L::store(batch.dvx + l, dv.x), L::store(batch.dvy + l, dv.y);
      L::store(batch.dvz + l, dv.z);
      L::store(batch.wix + l, bi.spin.x), L::store(batch.wiy + l, bi.spin.y);
      L::store(batch.wiz + l, bi.spin.z);
      L::store(batch.wjx + l, bj.spin.x), L::store(batch.wjy + l, bj.spin.y);
      L::store(batch.wjz + l, bj.spin.z);
      L::store(batch.onx + l, onx), L::store(batch.ony + l, ony), L::store(batch.onz + l, onz);
      L::store(batch.osx + l, osx), L::store(batch.osy + l, osy), L::store(batch.osz + l, osz);
      L::store(ij + l, pair);
      L::store(touch + l, touching);
      is[l] = i0, is[l + 1] = i1, is[l + 2] = i2, is[l + 3] = i3;
      js[l] = j0, js[l + 1] = j1, js[l + 2] = j2, js[l + 3] = j3;
      lanes += 4;
      k += 4;
    }
    if (lanes == 0) return k;

    batch.size = lanes;
    batch.pad();
    contact_batch_kernel::update<L>(batch, a.stiffness_ratio, a.tan_phi, a.dt);

    // The records written back, four at a time, the lanes that do not touch as zeros.
    for (int l = 0; l < lanes; l += 4) {
      const V touching = L::load(touch + l);
      auto keep = [&](const double* p) { return _mm256_and_pd(touching, L::load(p + l)); };
      double* const r0 = reinterpret_cast<double*>(a.contacts + k0 + l);
      V w0, w1, w2, w3;
      L::transpose(L::load(ij + l), keep(batch.fn), keep(batch.nx), keep(batch.ny), w0, w1, w2, w3);
      _mm256_store_pd(r0, w0);
      _mm256_store_pd(r0 + 8, w1);
      _mm256_store_pd(r0 + 16, w2);
      _mm256_store_pd(r0 + 24, w3);
      L::transpose(keep(batch.nz), keep(batch.sx), keep(batch.sy), keep(batch.sz), w0, w1, w2, w3);
      _mm256_store_pd(r0 + 4, w0);
      _mm256_store_pd(r0 + 12, w1);
      _mm256_store_pd(r0 + 20, w2);
      _mm256_store_pd(r0 + 28, w3);
      // What each lane adds to its particles, as rows laid out as a ForceTorque (force,
      // then torque): −(F, arm_i n × F_t) on i and (F, torque) on j.
      const V fx = keep(batch.fx), fy = keep(batch.fy), fz = keep(batch.fz);
      L::transpose(fx, fy, fz, keep(batch.mix), w0, w1, w2, w3);
      store_rows(on_i + l, w0, w1, w2, w3, keep(batch.miy), keep(batch.miz));
      L::transpose(fx, fy, fz, keep(batch.tjx), w0, w1, w2, w3);
      store_rows(on_j + l, w0, w1, w2, w3, keep(batch.tjy), keep(batch.tjz));
    }

    // The sums per particle, lane by lane in list order, as the batched path's flush (one
    // subtraction or addition per component, the same as Vec3's).
    for (int l = 0; l < lanes; ++l) {
      double* const reaction = a.reactions[is[l]].force.data();
      _mm256_storeu_pd(reaction, _mm256_loadu_pd(reaction) - _mm256_load_pd(on_i[l]));
      _mm_storeu_pd(reaction + 4, _mm_sub_pd(_mm_loadu_pd(reaction + 4), _mm_load_pd(on_i[l] + 4)));
      // A deferred partner's action goes to its contact's result, for pass 2.
      if (a.deferred[js[l]]) {
        double* const result = a.results[k0 + l].force.data();
        _mm256_storeu_pd(result, _mm256_load_pd(on_j[l]));
        _mm_storeu_pd(result + 4, _mm_load_pd(on_j[l] + 4));
        continue;
      }
      double* const action = a.actions[js[l]].force.data();
      _mm256_storeu_pd(action, _mm256_loadu_pd(action) + _mm256_load_pd(on_j[l]));
      _mm_storeu_pd(action + 4, _mm_add_pd(_mm_loadu_pd(action + 4), _mm_load_pd(on_j[l] + 4)));
    }
    if (stopped) return k;
  }
}

} // namespace gouge
