// Steady Darcy flow through the pore network: mass balance and the
// permeability against Kozeny-Carman.
#include "packings.hpp"
#include "pfv/permeability.hpp"
#include "pfv/pore_network_builder.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gouge::pfv {
namespace {

MeshFrame frame_of(const Scene& s) {
  return mesh_frame_of(s);
}

// In steady flow the incompressible network conserves mass exactly: what
// enters through the bottom plate's cells leaves through the top plate's.
// A direct Cholesky solve leaves a residual near machine precision times the
// condition number, far below the 1e-9 asked.
TEST(Permeability, SteadyFlowConservesMass) {
  const Scene s = testing::random_packing({});
  const PoreNetwork net = build_pore_network(frame_of(s), {});
  const PermeabilityResult r = measure_permeability(net);
  ASSERT_GT(r.inflow, 0.0);
  EXPECT_NEAR(r.outflow / r.inflow, 1.0, 1e-9);
}

// Kozeny-Carman k = D^2 n^3 / (180 (1 - n)^2) (D the mean diameter) describes
// random sphere packings to within tens of percent; the PFV network's
// permeability (Chareyre et al. 2012 compare it with experiments and
// Lattice-Boltzmann) must fall within a factor 2 of it. Across the layer (k_y)
// the whole gap counts; along the plates the looser, slip-walled layers next
// to the plates carry much of the flow in a gap of ~10 diameters, so the bulk
// comparison uses the flow through the central half of the gap (k_x, k_z core).
TEST(Permeability, WithinAFactorTwoOfKozenyCarman) {
  testing::RandomPackingSpec spec;
  spec.count = 600;
  const Scene s = testing::random_packing(spec);
  const PoreNetwork net = build_pore_network(frame_of(s), {});
  const PermeabilityResult r = measure_permeability(net);
  const double d = testing::mean_diameter(s), n = testing::porosity(s);
  const double kc = d * d * n * n * n / (180 * (1 - n) * (1 - n));
  std::printf("n = %.3f  D = %.3g m  k_KC = %.3g  k = (%.3g, %.3g, %.3g) core (%.3g, %.3g) m^2\n",
              n, d, kc, r.kx, r.ky, r.kz, r.kx_core, r.kz_core);
  for (double k : {r.ky, r.kx_core, r.kz_core}) {
    EXPECT_GT(k, kc / 2);
    EXPECT_LT(k, kc * 2);
  }
}

// The profile splits the same two flows by height. Along the plates every throat's flow
// is counted in exactly one slab of equal thickness, so the slabs' mean k_x and k_z are
// the layer's to round-off. Across them the slabs are in series: the layer's pressure
// drop is the sum of the slabs', so the harmonic mean of their k_y is the layer's k_y up
// to how well a least-squares slope over each slab's cells stands for its drop (and the
// imposed cells at the plates, which no slab counts): 10% on this small packing.
TEST(Permeability, ProfileSlabsAddUpToTheLayer) {
  testing::RandomPackingSpec spec;
  spec.count = 600;
  const Scene s = testing::random_packing(spec);
  const PoreNetwork net = build_pore_network(frame_of(s), {});
  const int slabs = 4;
  const PermeabilityResult r = measure_permeability(net, slabs);
  ASSERT_EQ(r.profile.size(), static_cast<std::size_t>(slabs));
  double kx = 0, kz = 0, ky_inverse = 0;
  std::size_t cells = 0;
  for (const PermeabilitySlab& slab : r.profile) {
    kx += slab.kx / slabs;
    kz += slab.kz / slabs;
    ASSERT_TRUE(std::isfinite(slab.ky)) << slab.y_low;
    ky_inverse += 1 / slab.ky / slabs;
    EXPECT_GT(slab.porosity, 0.2);
    EXPECT_LT(slab.porosity, 0.7);
    cells += slab.cells;
  }
  std::printf("slabs: k_x mean / k_x - 1 = %.2e, k_y harmonic mean / k_y = %.4f\n",
              kx / r.kx - 1, 1 / ky_inverse / r.ky);
  EXPECT_NEAR(kx / r.kx, 1.0, 1e-12);
  EXPECT_NEAR(kz / r.kz, 1.0, 1e-12);
  EXPECT_NEAR(1 / ky_inverse / r.ky, 1.0, 0.10);
  EXPECT_EQ(cells, r.cells);
  EXPECT_DOUBLE_EQ(r.profile.front().y_low, s.plates[kBottom].position.y());
  EXPECT_DOUBLE_EQ(r.profile.back().y_high, s.plates[kTop].position.y());
  // Without slabs, no profile and the same tensor.
  const PermeabilityResult plain = measure_permeability(net);
  EXPECT_TRUE(plain.profile.empty());
  EXPECT_EQ(plain.kx, r.kx);
  EXPECT_EQ(plain.ky, r.ky);
}

} // namespace
} // namespace gouge::pfv
