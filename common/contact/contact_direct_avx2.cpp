// The direct path of the contacts effect (contact_direct.hpp). This file is compiled with
// -mavx2 and without fused multiply-add (common/CMakeLists.txt), and only called when
// simd::supports(simd::Lanes::avx2).
#include "contact/contact_batch_kernel.hpp"
#include "contact/contact_direct.hpp"
#include "contact/normal_linear.hpp"
#include "core/simd_lanes.hpp"
#include "dem/neighbour_search.hpp"

#include <algorithm>
#include <cstddef>
#include <cstring>

namespace gouge {

namespace {

using L = simd::Avx2;
using V = __m256d;
using W = simd::V3<L>;

static_assert(sizeof(Contact) == 8 * sizeof(double) && alignof(Contact) == 64);
static_assert(offsetof(Contact, normal_force) == 8);
static_assert(sizeof(ForceTorque) == 6 * sizeof(double));

/// The centres and radii of four bodies, one per lane (the first four doubles of each).
struct Spheres {
  V x, y, z, radius;
};

[[gnu::always_inline]] inline Spheres load_spheres(const ContactBody* bodies, std::int32_t p0,
                                                   std::int32_t p1, std::int32_t p2,
                                                   std::int32_t p3) {
  Spheres s;
  L::transpose(_mm256_loadu_pd(&bodies[p0].x), _mm256_loadu_pd(&bodies[p1].x),
               _mm256_loadu_pd(&bodies[p2].x), _mm256_loadu_pd(&bodies[p3].x), s.x, s.y, s.z,
               s.radius);
  return s;
}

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
  const Spheres s = load_spheres(bodies, p0, p1, p2, p3);
  Bodies b;
  b.x = s.x, b.y = s.y, b.z = s.z, b.radius = s.radius;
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

/// The last two doubles of four lanes' rows of six, from the lanes of e and f.
[[gnu::always_inline]] inline void row_ends(V e, V f, __m128d ends[4]) {
  const V lo = _mm256_unpacklo_pd(e, f), hi = _mm256_unpackhi_pd(e, f); // e0 f0 e2 f2, e1 f1 e3 f3
  ends[0] = _mm256_castpd256_pd128(lo);
  ends[1] = _mm256_castpd256_pd128(hi);
  ends[2] = _mm256_extractf128_pd(lo, 1);
  ends[3] = _mm256_extractf128_pd(hi, 1);
}

/// Branch vector i → j (shortest image along x and z), its squared length and r_i + r_j,
/// as ContactEngine::law_on_range forms them.
struct Branch {
  V dx, dy, dz, dist2, reach;
};

struct Cell {
  V x, z, inverse_x, inverse_z;
};

/// A difference's squared length, its x and z first taken to their shortest image
/// (Cell::shortest, then Vec3::squaredNorm's order).
[[gnu::always_inline]] inline V periodic_length2(V& dx, V dy, V& dz, const Cell& cell) {
  constexpr int kRound = _MM_FROUND_CUR_DIRECTION | _MM_FROUND_NO_EXC; // std::nearbyint
  dx = dx - cell.x * _mm256_round_pd(dx * cell.inverse_x, kRound);
  dz = dz - cell.z * _mm256_round_pd(dz * cell.inverse_z, kRound);
  return (dx * dx + dy * dy) + dz * dz;
}

[[gnu::always_inline]] inline Branch branch(V xi, V yi, V zi, V ri, V xj, V yj, V zj, V rj,
                                            const Cell& cell) {
  Branch b;
  b.dx = xj - xi, b.dz = zj - zi;
  b.dy = yj - yi;
  b.dist2 = periodic_length2(b.dx, b.dy, b.dz, cell);
  b.reach = ri + rj;
  return b;
}

/// For each touching mask of four lanes (bit t set when lane t touches), the touching
/// lanes' numbers in order, and how many there are.
struct Compaction {
  alignas(16) std::int32_t lane[16][4];
  std::int32_t count[16];
};

constexpr Compaction make_compaction() {
  Compaction c{};
  for (int mask = 0; mask < 16; ++mask) {
    int n = 0;
    for (int t = 0; t < 4; ++t)
      if (mask >> t & 1) c.lane[mask][n++] = t;
    c.count[mask] = n;
  }
  return c;
}

constexpr Compaction kCompaction = make_compaction();

/// Four particles' forces and torques, each packed as twelve doubles in three vectors.
struct PackedRows {
  V f0, f1, f2, t0, t1, t2;
};

/// Four particles' rows of six (force, torque): 24 doubles in six vectors.
struct Rows {
  V r0, r1, r2, r3, r4, r5;
};

[[gnu::always_inline]] inline Rows load_rows(const double* rows) {
  return {_mm256_loadu_pd(rows),      _mm256_loadu_pd(rows + 4),  _mm256_loadu_pd(rows + 8),
          _mm256_loadu_pd(rows + 12), _mm256_loadu_pd(rows + 16), _mm256_loadu_pd(rows + 20)};
}

/// Four particles' rows split into their forces and torques packed as Vec3 arrays are.
[[gnu::always_inline]] inline PackedRows split_rows(const Rows& rows) {
  const V r0 = rows.r0, r1 = rows.r1, r2 = rows.r2, r3 = rows.r3, r4 = rows.r4, r5 = rows.r5;
  const __m128d lo1 = _mm256_castpd256_pd128(r1), lo2 = _mm256_castpd256_pd128(r2);
  const __m128d lo3 = _mm256_castpd256_pd128(r3), lo4 = _mm256_castpd256_pd128(r4);
  const __m128d lo5 = _mm256_castpd256_pd128(r5);
  const __m128d hi0 = _mm256_extractf128_pd(r0, 1), hi1 = _mm256_extractf128_pd(r1, 1);
  const __m128d hi2 = _mm256_extractf128_pd(r2, 1), hi3 = _mm256_extractf128_pd(r3, 1);
  const __m128d hi4 = _mm256_extractf128_pd(r4, 1);
  auto join = [](__m128d a, __m128d b) {
    return _mm256_insertf128_pd(_mm256_castpd128_pd256(a), b, 1);
  };
  PackedRows p;
  // Forces: doubles 0 1 2 6 | 7 8 12 13 | 14 18 19 20 of the 24.
  p.f0 = _mm256_blend_pd(r0, _mm256_permute_pd(r1, 0b0000), 0b1000);
  p.f1 = join(_mm_shuffle_pd(hi1, lo2, 0b01), lo3);
  p.f2 = join(_mm_unpacklo_pd(hi3, hi4), _mm_shuffle_pd(hi4, lo5, 0b01));
  // Torques: doubles 3 4 5 9 | 10 11 15 16 | 17 21 22 23.
  p.t0 = join(_mm_shuffle_pd(hi0, lo1, 0b01), _mm_unpackhi_pd(lo1, lo2));
  p.t1 = join(hi2, _mm_shuffle_pd(hi3, lo4, 0b01));
  p.t2 = _mm256_blend_pd(r5, _mm256_permute_pd(r4, 0b0001), 0b0001);
  return p;
}

} // namespace

std::ptrdiff_t sum_particles_avx2(const ParticleSumArgs& args, std::ptrdiff_t p,
                                  std::ptrdiff_t end) {
  const ParticleSumArgs a = args;
  for (; p + 4 <= end; p += 4) {
    std::uint32_t deferred;
    std::memcpy(&deferred, a.deferred + p, sizeof deferred);
    if (deferred) break;
    double* const sums_i = a.reactions[p].force.data();
    double* const sums_j = a.actions[p].force.data();
    const Rows reaction = load_rows(sums_i);
    const Rows action = load_rows(sums_j);
    // Zero for the next step's pass 1, in lines this pass has just read (the copy of the
    // bodies had zeroed them, fetching 96 bytes a particle for it). Written out: as a
    // loop, GCC calls it a memset and emits a slow `rep stos`.
    const V zero = L::zero();
    _mm256_storeu_pd(sums_i, zero), _mm256_storeu_pd(sums_i + 4, zero);
    _mm256_storeu_pd(sums_i + 8, zero), _mm256_storeu_pd(sums_i + 12, zero);
    _mm256_storeu_pd(sums_i + 16, zero), _mm256_storeu_pd(sums_i + 20, zero);
    _mm256_storeu_pd(sums_j, zero), _mm256_storeu_pd(sums_j + 4, zero);
    _mm256_storeu_pd(sums_j + 8, zero), _mm256_storeu_pd(sums_j + 12, zero);
    _mm256_storeu_pd(sums_j + 16, zero), _mm256_storeu_pd(sums_j + 20, zero);
    double* const f = a.force[p].data();
    double* const t = a.torque[p].data();
    if (a.set) { // the rows added before they are split: the same additions, one split
      const PackedRows sum =
          split_rows({reaction.r0 + action.r0, reaction.r1 + action.r1, reaction.r2 + action.r2,
                      reaction.r3 + action.r3, reaction.r4 + action.r4, reaction.r5 + action.r5});
      _mm256_storeu_pd(f, sum.f0), _mm256_storeu_pd(f + 4, sum.f1);
      _mm256_storeu_pd(f + 8, sum.f2);
      _mm256_storeu_pd(t, sum.t0), _mm256_storeu_pd(t + 4, sum.t1);
      _mm256_storeu_pd(t + 8, sum.t2);
      continue;
    }
    const PackedRows r = split_rows(reaction);
    const PackedRows q = split_rows(action);
    _mm256_storeu_pd(f, (_mm256_loadu_pd(f) + r.f0) + q.f0);
    _mm256_storeu_pd(f + 4, (_mm256_loadu_pd(f + 4) + r.f1) + q.f1);
    _mm256_storeu_pd(f + 8, (_mm256_loadu_pd(f + 8) + r.f2) + q.f2);
    _mm256_storeu_pd(t, (_mm256_loadu_pd(t) + r.t0) + q.t0);
    _mm256_storeu_pd(t + 4, (_mm256_loadu_pd(t + 4) + r.t1) + q.t1);
    _mm256_storeu_pd(t + 8, (_mm256_loadu_pd(t + 8) + r.t2) + q.t2);
  }
  return p;
}

std::int32_t law_direct_avx2(const DirectContactArgs& args, std::int32_t k, std::int32_t k_end) {
  // A local copy: the compiler then knows that no store of the loop changes the pointers.
  const DirectContactArgs a = args;
  const Cell cell{L::splat(a.cell_x), L::splat(a.cell_z), L::splat(a.inverse_x),
                  L::splat(a.inverse_z)};
  const V zero = L::zero(), two_modulus = L::splat(2 * a.contact_modulus);
  constexpr int kCapacity = ContactBatch::capacity;
  static_assert(kCapacity % 4 == 0);
  // Four passes over a batch of 32 touching candidates: which candidates touch, four at a
  // time from the spheres alone (about 30% do not, and every later pass skips them); the
  // inputs of those that do; the law on the whole batch (its loops are short and
  // independent, so the processor overlaps the long sqrt and divide chains of several
  // lanes); the records and the sums. The touching ones of the last four tested that do
  // not fit (up to three) are carried to the next batch, so every batch but the last
  // before a stop is full: ending each at the last whole four left 2 of 32 lanes idle in
  // the later passes (paper shear). They stay in list order.
  ContactBatch batch;
  alignas(16) std::int32_t kk[kCapacity + 4]; // per lane, its candidate, and those carried
  alignas(32) double ij[kCapacity];           // per lane, the record's (i, j)
  const std::int32_t* const ijs = reinterpret_cast<const std::int32_t*>(ij);
  int carried = 0;      // touching candidates carried to the next batch
  bool stopped = false; // at a plate contact or at the tail
  for (;;) {
    int lanes = carried;
    while (!stopped && lanes < kCapacity) {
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
      const Spheres si = load_spheres(a.bodies, c[0].i, c[1].i, c[2].i, c[3].i);
      const Spheres sj = load_spheres(a.bodies, j0, j1, j2, j3);
      const Branch d = branch(si.x, si.y, si.z, si.radius, sj.x, sj.y, sj.z, sj.radius, cell);
      const int touching =
          _mm256_movemask_pd(_mm256_cmp_pd(d.dist2, d.reach * d.reach, _CMP_LT_OQ));
      // A pair that touched and no longer does is cleared (rare): no force, no history,
      // no result. The others that do not touch already hold zeros.
      const V old_fn =
          _mm256_set_pd(c[3].normal_force, c[2].normal_force, c[1].normal_force, c[0].normal_force);
      if (const int lost = _mm256_movemask_pd(L::greater(old_fn, zero)) & ~touching)
        for (int t = 0; t < 4; ++t)
          if (lost >> t & 1) {
            c[t] = Contact{c[t].i, c[t].j};
            a.results[k + t] = ForceTorque{};
          }
      _mm_storeu_si128(
          reinterpret_cast<__m128i*>(kk + lanes),
          _mm_add_epi32(_mm_set1_epi32(k), _mm_load_si128(reinterpret_cast<const __m128i*>(
                                               kCompaction.lane[touching]))));
      lanes += kCompaction.count[touching];
      k += 4;
    }
    if (lanes == 0) return k; // stopped, nothing touching since the last batch
    carried = std::max(0, lanes - kCapacity);
    lanes -= carried;

    // The inputs, four touching candidates at a time; the last group is completed with
    // copies of its last candidate, which the records and the sums leave out.
    for (int l = lanes; l % 4; ++l)
      kk[l] = kk[lanes - 1];
    for (int l = 0; l < lanes; l += 4) {
      const Contact* const c0 = a.contacts + kk[l];
      const Contact* const c1 = a.contacts + kk[l + 1];
      const Contact* const c2 = a.contacts + kk[l + 2];
      const Contact* const c3 = a.contacts + kk[l + 3];
      // The records: (i j, f_n, normal, F_t), two rows of four doubles each.
      auto row = [](const Contact* c, int half) {
        return _mm256_load_pd(reinterpret_cast<const double*>(c) + 4 * half);
      };
      V pair, old_fn, onx, ony, onz, osx, osy, osz; // old_fn: the law needs no old f_n
      L::transpose(row(c0, 0), row(c1, 0), row(c2, 0), row(c3, 0), pair, old_fn, onx, ony);
      L::transpose(row(c0, 1), row(c1, 1), row(c2, 1), row(c3, 1), onz, osx, osy, osz);

      const Bodies bi = load_bodies(a.bodies, c0->i, c1->i, c2->i, c3->i);
      const Bodies bj = load_bodies(a.bodies, c0->j, c1->j, c2->j, c3->j);
      const Branch d = branch(bi.x, bi.y, bi.z, bi.radius, bj.x, bj.y, bj.z, bj.radius, cell);
      // The law's first stage here, from registers.
      contact_batch_kernel::store_normal_and_overlap<L>(batch, l, W{d.dx, d.dy, d.dz}, d.dist2,
                                                        d.reach);
      L::store(batch.ri + l, bi.radius), L::store(batch.rj + l, bj.radius);
      // The normal part's stiffness from the radii at hand (the list's per-candidate copy
      // would be 320 KB more to read a step).
      L::store(batch.kn + l,
               contact_parts::LinearNormal::stiffness<L>(two_modulus, bi.radius, bj.radius));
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
    }

    batch.size = (lanes + 3) / 4 * 4; // whole groups, every lane of them gathered above
    contact_batch_kernel::prepare_after_normals<L>(batch, a.dt);

    // The law's last stage, the records written back and the sums per particle, four
    // lanes at a time (the last group may hold fewer), lane by lane in list order as the
    // batched path's flush (one subtraction or addition per component, the same as
    // Vec3's). The last stage's results go straight from registers into the rows. A pair
    // that does not touch would add +0, which changes no sum.
    for (int l = 0; l < lanes; l += 4) {
      const contact_batch_kernel::GroupForces<L> g =
          contact_batch_kernel::forces_of_group<L>(batch, l, a.stiffness_ratio, a.tan_phi, a.dt);
      V w[4], u[4];
      L::transpose(L::load(ij + l), g.fn, g.normal.x, g.normal.y, w[0], w[1], w[2], w[3]);
      L::transpose(g.normal.z, g.shear.x, g.shear.y, g.shear.z, u[0], u[1], u[2], u[3]);
      // What each lane adds to its particles, as rows laid out as a ForceTorque (force,
      // then torque): −(F, arm_i n × F_t) on i and (F, torque) on j.
      V on_i[4], on_j[4];
      __m128d on_i_end[4], on_j_end[4];
      L::transpose(g.force.x, g.force.y, g.force.z, g.moment_i.x, on_i[0], on_i[1], on_i[2],
                   on_i[3]);
      row_ends(g.moment_i.y, g.moment_i.z, on_i_end);
      L::transpose(g.force.x, g.force.y, g.force.z, g.torque_j.x, on_j[0], on_j[1], on_j[2],
                   on_j[3]);
      row_ends(g.torque_j.y, g.torque_j.z, on_j_end);
      const int n = std::min(4, lanes - l);
#pragma GCC unroll 4
      for (int m = 0; m < 4; ++m) {
        if (m == n) break;
        double* const r = reinterpret_cast<double*>(a.contacts + kk[l + m]);
        _mm256_store_pd(r, w[m]);
        _mm256_store_pd(r + 4, u[m]);
        double* const reaction = a.reactions[ijs[2 * (l + m)]].force.data();
        _mm256_storeu_pd(reaction, _mm256_loadu_pd(reaction) - on_i[m]);
        _mm_storeu_pd(reaction + 4, _mm_sub_pd(_mm_loadu_pd(reaction + 4), on_i_end[m]));
        // A deferred partner's action goes to its contact's result, for pass 2.
        const std::int32_t j = ijs[2 * (l + m) + 1];
        if (a.deferred[j]) {
          double* const result = a.results[kk[l + m]].force.data();
          _mm256_storeu_pd(result, on_j[m]);
          _mm_storeu_pd(result + 4, on_j_end[m]);
          continue;
        }
        double* const action = a.actions[j].force.data();
        _mm256_storeu_pd(action, _mm256_loadu_pd(action) + on_j[m]);
        _mm_storeu_pd(action + 4, _mm_add_pd(_mm_loadu_pd(action + 4), on_j_end[m]));
      }
    }
    for (int l = 0; l < carried; ++l)
      kk[l] = kk[kCapacity + l];
    if (stopped && carried == 0) return k;
  }
}

std::ptrdiff_t copy_bodies_avx2(const BodyCopyArgs& args, std::ptrdiff_t p, std::ptrdiff_t end,
                                std::ptrdiff_t count, double& first, double& second) {
  const BodyCopyArgs a = args;
  const Cell cell{L::splat(a.cell_x), L::splat(a.cell_z), L::splat(a.inverse_x),
                  L::splat(a.inverse_z)};
  const V zero = L::zero();
  // The two largest per lane: the two largest of all are among them.
  V first4 = zero, second4 = zero;
  for (; p + 4 <= end && p + 4 < count; p += 4) {
#pragma GCC unroll 4
    for (int m = 0; m < 4; ++m) {
      // Rows (x y z r)(vx vy vz wx)(wy wz): a vector's fourth double is the next
      // particle's first, replaced.
      double* const row = &a.bodies[p + m].x;
      const double* const x = a.position[p + m].data();
      const double* const v = a.velocity[p + m].data();
      const double* const w = a.spin[p + m].data();
      _mm256_storeu_pd(
          row, _mm256_blend_pd(_mm256_loadu_pd(x), _mm256_broadcast_sd(a.radius + p + m), 0b1000));
      _mm256_storeu_pd(row + 4,
                       _mm256_blend_pd(_mm256_loadu_pd(v), _mm256_broadcast_sd(w), 0b1000));
      _mm_storeu_pd(row + 8, _mm_loadu_pd(w + 1));
    }
    if (!a.reference) continue;
    // The four displacements as NeighbourSearch::displacement2 forms them: the
    // differences on the twelve packed coordinates, then x, y and z apart.
    const double* const x = a.position[p].data();
    const double* const b = a.reference[p].data();
    const V d0 = _mm256_loadu_pd(x) - _mm256_loadu_pd(b);         // x0 y0 z0 x1
    const V d1 = _mm256_loadu_pd(x + 4) - _mm256_loadu_pd(b + 4); // y1 z1 x2 y2
    const V d2 = _mm256_loadu_pd(x + 8) - _mm256_loadu_pd(b + 8); // z2 x3 y3 z3
    const V lo = _mm256_permute2f128_pd(d0, d2, 0x30);            // x0 y0 y3 z3
    const V hi = _mm256_permute2f128_pd(d0, d2, 0x21);            // z0 x1 z2 x3
    V dx = _mm256_blend_pd(_mm256_blend_pd(lo, d1, 0b0100), hi, 0b1010);
    const V dy = _mm256_permute_pd(_mm256_blend_pd(lo, d1, 0b1001), 0b0101);
    V dz = _mm256_blend_pd(_mm256_blend_pd(hi, d1, 0b0010), lo, 0b1000);
    const V d = periodic_length2(dx, dy, dz, cell);
    second4 = _mm256_max_pd(second4, _mm256_min_pd(d, first4));
    first4 = _mm256_max_pd(first4, d);
  }
  alignas(32) double lanes[8];
  _mm256_store_pd(lanes, first4);
  _mm256_store_pd(lanes + 4, second4);
  for (double d : lanes)
    NeighbourSearch::keep_two_largest(d, first, second);
  return p;
}

} // namespace gouge
