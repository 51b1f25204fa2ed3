// The pore partition and its geometry on a dense random packing and a lattice.
#include "packings.hpp"
#include "pfv/periodic_triangulation.hpp"
#include "pfv/pore_geometry.hpp"
#include "pfv/pore_network_builder.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace gouge::pfv {
namespace {

MeshFrame frame_of(const Scene& s) {
  return mesh_frame_of(s);
}

// The pore geometry's own atan2 (Cephes' rational approximant) must agree with
// the library's to round-off over the whole upper half-plane, at every scale:
// solid angles and sector angles are sums of it, so an error there would be
// a systematic error in every fluid volume and throat area.
TEST(PoreGeometry, UpperAtan2MatchesTheLibraryToRoundOff) {
  double worst = 0;
  for (int i = 0; i <= 20000; ++i) {
    const double angle = std::numbers::pi * i / 20000.0;
    for (double scale : {1e-12, 1e-4, 1.0, 1e6}) {
      const double y = std::abs(scale * std::sin(angle)), x = scale * std::cos(angle);
      worst = std::max(worst, std::abs(upper_atan2(y, x) - std::atan2(y, x)));
    }
  }
  EXPECT_LT(worst, 4 * std::numeric_limits<double>::epsilon()); // a few ulp of pi
  EXPECT_EQ(upper_atan2(0.0, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(upper_atan2(0.0, -1.0), std::numbers::pi);
  EXPECT_DOUBLE_EQ(upper_atan2(1.0, 0.0), std::numbers::pi / 2);
  EXPECT_TRUE(std::isnan(upper_atan2(std::nan(""), 1.0)));
  EXPECT_TRUE(std::isnan(upper_atan2(1.0, std::nan(""))));
}

// Each periodic family of cells is kept once, and the tetrahedra plus the
// prisms above the plates partition the layer: their volumes add up to
// gap * Lx * Lz up to round-off (1e-10 relative, far above 1e-16 per cell).
TEST(PoreNetwork, RealCellsTileThePeriodicLayer) {
  const Scene s = testing::random_packing({});
  const PoreNetwork net = build_pore_network(frame_of(s), {});
  double sum = 0;
  for (double v : net.region_volume)
    sum += v;
  EXPECT_NEAR(sum / layer_volume(net.frame), 1.0, 1e-10);
  EXPECT_GT(net.cell_count(), 5 * s.particles.size());
  EXPECT_EQ(net.topology.unmatched_facets, 0u);
  // Every facet of every cell is a throat, each throat seen from both of its cells.
  std::vector<int> seen(net.throat_count(), 0);
  for (const auto& ct : net.cell_throat)
    for (std::int32_t e : ct) {
      ASSERT_GE(e, 0);
      seen[e / 2] += 1 << (e & 1);
    }
  for (int v : seen)
    EXPECT_EQ(v, 3);
}

// The sphere sectors r^3 Omega / 3 of all cells add up to the volume of the
// spheres: the solid angles around each sphere close to 4 pi (prism corners
// included). Sphere overlaps and the fluid-volume floor make the sum differ
// from sum 4/3 pi r^3 by less than 1% in this relaxed packing.
TEST(PoreNetwork, SolidSectorsAddUpToTheSpheres) {
  const Scene s = testing::random_packing({});
  const PoreNetwork net = build_pore_network(frame_of(s), {});
  double sectors = 0, spheres = 0;
  for (std::size_t c = 0; c < net.cell_count(); ++c)
    sectors += net.region_volume[c] - net.fluid_volume[c];
  for (double r : s.particles.radius)
    spheres += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  EXPECT_NEAR(sectors / spheres, 1.0, 0.01);
}

// The power centres of two cells sharing a facet lie on the facet's normal
// line, in the order of the normal (a regular triangulation's dual edge is
// orthogonal to the facet and consistently oriented), so conductances are
// finite and non-negative.
TEST(PoreNetwork, ThroatsJoinPowerCentresAlongTheirNormal) {
  const Scene s = testing::random_packing({});
  const PoreNetwork net = build_pore_network(frame_of(s), {});
  for (std::size_t t = 0; t < net.throat_count(); ++t) {
    const auto [a, b] = net.throat_cells[t];
    if (net.throat_area[t] == 0) continue;
    const Vec3 d = net.centre[b] + net.frame.shift(net.throat_shift[t][0], net.throat_shift[t][1]) -
                   net.centre[a];
    const double scale = 2 * s.particles.radius[0];
    EXPECT_GE(d.dot(net.throat_normal[t]), -1e-9 * scale) << "throat " << t;
    EXPECT_LE((d - d.dot(net.throat_normal[t]) * net.throat_normal[t]).norm(), 1e-6 * scale);
    EXPECT_GE(net.conductance[t], 0.0);
    EXPECT_TRUE(std::isfinite(net.conductance[t]));
  }
}

// A cubic lattice: all eight corners of each lattice cube are cospherical, so
// CGAL resolves the degeneracy symbolically; the network must still tile the
// layer and give finite conductances.
TEST(PoreNetwork, CubicLatticeIsTriangulatedConsistently) {
  const Scene s = testing::cubic_lattice(5, 4, 5, 0.5e-4, 1e-4);
  const PoreNetwork net = build_pore_network(frame_of(s), {});
  double sum = 0;
  for (double v : net.region_volume)
    sum += v;
  EXPECT_NEAR(sum / layer_volume(net.frame), 1.0, 1e-10);
  for (double k : net.conductance) {
    EXPECT_TRUE(std::isfinite(k));
    EXPECT_GE(k, 0.0);
  }
}

// The plates are two huge spheres, which are not periodic: the two copies of a seam
// see a plate tilted by L / R against each other, and a configuration near
// co-spherical with the plate can then be triangulated one way in a real cell and
// the other way in its image (a facet without a periodic counterpart). That ended a
// paper-size injection (glued particles resting on the top plate through a slow
// creep); the builder retries with flatter plates. Here the random packing is
// triangulated with strongly curved plates (R = the sample's extent, a tilt of order
// 1 between the copies; measured: 12 unmatched facets, and still 5 at 10 x the
// extent), which must leave unmatched facets, and with the default radius and the
// retries' flatter ones, which must leave none.
TEST(PoreNetwork, PlateSpheresFlatEnoughKeepThePeriodicMatching) {
  const Scene s = testing::random_packing({});
  const MeshFrame frame = frame_of(s);
  const double margin = 4 * *std::max_element(frame.radius.begin(), frame.radius.end());
  EXPECT_GT(triangulate_periodic(frame, margin, 1.0).unmatched_facets, 0u);
  for (double factor : {kPlateSphereFactor, 30 * kPlateSphereFactor, 900 * kPlateSphereFactor})
    EXPECT_EQ(triangulate_periodic(frame, margin, factor).unmatched_facets, 0u) << factor;
}

} // namespace
} // namespace gouge::pfv
