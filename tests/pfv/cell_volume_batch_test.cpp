// The batched fluid volumes of interior cells (pfv/cell_volume_batch.hpp) against
// cell_volume, cell by cell: the pfv effect uses whichever instruction set the processor
// has for the once-per-step update, and the network builder the one-cell path, so the two
// must give the same bits or dV/dt would see a difference of paths as a volume change.
#include "pfv/cell_volume_batch.hpp"
#include "pfv/pore_geometry.hpp"

#include <gtest/gtest.h>

#include <random>

namespace gouge::pfv {
namespace {

/// Random tetrahedra of every shape (well-shaped, slivers, caps whose apex sees nearly a
/// half-space, flat and repeated vertices) over periodic images.
struct Cells {
  MeshFrame frame;
  std::vector<std::array<MeshVertex, 4>> cells;
};

Cells random_cells(int count) {
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> u(0, 1);
  Cells out;
  out.frame.cell_size = Vec3(1e-3, 1e-3, 1e-3);
  const int particles = 4 * count;
  for (int p = 0; p < particles; ++p) {
    out.frame.position.push_back(1e-3 * Vec3(u(rng), u(rng), u(rng)));
    out.frame.radius.push_back(1e-4 * (0.66 + 0.67 * u(rng)));
  }
  for (int c = 0; c < count; ++c) {
    std::array<MeshVertex, 4> cell;
    for (int k = 0; k < 4; ++k)
      cell[k] = {static_cast<std::int32_t>(4 * c + k), static_cast<std::int16_t>(c % 3 - 1),
                 static_cast<std::int16_t>((c / 3) % 2)};
    auto& x = out.frame.position;
    const Vec3 base = x[4 * c];
    switch (c % 6) {
    case 0: // a small, well-shaped cell around the first vertex
      for (int k = 1; k < 4; ++k)
        x[4 * c + k] = base + 2e-4 * Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
      break;
    case 1: // a sliver: the fourth vertex almost in the plane of the others
      x[4 * c + 3] = (x[4 * c] + x[4 * c + 1] + x[4 * c + 2]) / 3 + Vec3(0, 1e-12, 0);
      break;
    case 2: // flat: exactly coplanar
      x[4 * c + 3] = 0.5 * (x[4 * c] + x[4 * c + 1]);
      break;
    case 3: // two vertices at one place
      x[4 * c + 2] = x[4 * c + 1];
      break;
    case 4: // a cap: the fourth vertex just above the middle of a wide face
      x[4 * c + 3] = (x[4 * c] + x[4 * c + 1] + x[4 * c + 2]) / 3 + Vec3(0, 2e-6, 0);
      break;
    default: // as drawn: a random tetrahedron across the box
      break;
    }
    out.cells.push_back(cell);
  }
  return out;
}

void check_lanes(simd::Lanes lanes) {
  const Cells data = random_cells(4 * 150);
  const double min_fraction = 0.01;
  int floored = 0;
  for (std::size_t first = 0; first < data.cells.size(); first += CellVolumeBatch::capacity) {
    CellVolumeBatch b;
    for (int l = 0; l < CellVolumeBatch::capacity; ++l)
      for (int k = 0; k < 4; ++k) {
        const MeshVertex& v = data.cells[first + l][k];
        const Vec3 x = data.frame.vertex_position(v);
        b.x[k][l] = x.x(), b.y[k][l] = x.y(), b.z[k][l] = x.z();
        b.r[k][l] = data.frame.radius[v.particle];
      }
    interior_cell_volumes(lanes, b, min_fraction);
    for (int l = 0; l < CellVolumeBatch::capacity; ++l) {
      const CellVolume v = cell_volume(data.frame, data.cells[first + l], min_fraction);
      // Exact equality (NaN-free here): the batch promises the scalar operations.
      EXPECT_EQ(b.fluid[l], v.fluid) << "cell " << first + l;
      EXPECT_EQ(b.signed_region[l], v.signed_region) << "cell " << first + l;
      floored += v.fluid == min_fraction * v.region;
    }
  }
  // The floor and the sector subtraction must both have been exercised.
  EXPECT_GT(floored, 50);
  EXPECT_LT(floored, 550);
}

} // namespace

TEST(CellVolumeBatch, Sse2LanesMatchTheOneCellVolumesBitForBit) {
  check_lanes(simd::Lanes::sse2);
}

TEST(CellVolumeBatch, Avx2LanesMatchTheOneCellVolumesBitForBit) {
  if (!simd::supports(simd::Lanes::avx2)) GTEST_SKIP() << "no AVX2 on this processor";
  check_lanes(simd::Lanes::avx2);
}

TEST(CellVolumeBatch, Avx512LanesMatchTheOneCellVolumesBitForBit) {
  if (!simd::supports(simd::Lanes::avx512)) GTEST_SKIP() << "no AVX-512 on this processor";
  check_lanes(simd::Lanes::avx512);
}

} // namespace gouge::pfv
