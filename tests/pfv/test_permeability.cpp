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

} // namespace
} // namespace gouge::pfv
