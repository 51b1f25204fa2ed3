// The steady-state detector on synthetic series.
#include "core/random.hpp"
#include "dem/steady_state.hpp"

#include <cmath>
#include <gtest/gtest.h>

using namespace gouge;

namespace {
struct Series {
  std::vector<double> strain, mu, n, tau;
};
/// μ(γ) = f(γ) + noise of amplitude 0.02 (like a small sheared sample), n similar.
template <class F, class G>
Series make(F mu, G n, double max_strain, int samples, std::uint64_t seed) {
  Random rng(seed);
  Series s;
  for (int k = 0; k <= samples; ++k) {
    const double g = max_strain * k / samples;
    s.strain.push_back(g);
    s.mu.push_back(mu(g) + 0.02 * (rng.uniform() - 0.5));
    s.n.push_back(n(g) + 0.002 * (rng.uniform() - 0.5));
    s.tau.push_back(5e6 * s.mu.back());
  }
  return s;
}
} // namespace

// A peak then a plateau at 0.38 with noise: past min_strain the last window has no
// trend (the noise's slope over 100 samples is ~0.02/sqrt(100) per window, well under the
// 0.02 tolerance) and a band of ~0.006, so it is steady and the means are the plateau's
// to the noise level (0.005).
TEST(SteadyState, StopsOnAPlateau) {
  const Series s = make([](double g) { return 0.38 + 0.1 * std::exp(-g / 0.05); },
                        [](double g) { return 0.438 - 0.02 * std::exp(-g / 0.05); }, 0.6, 300, 3);
  const SteadyStateResult r = test_steady_state(s.strain, s.mu, s.n, s.tau, SteadyStateParams{});
  EXPECT_TRUE(r.steady);
  EXPECT_NEAR(r.friction_mean, 0.38, 0.005);
  EXPECT_NEAR(r.porosity_mean, 0.438, 0.001);
  EXPECT_NEAR(r.shear_stress_mean, 5e6 * 0.38, 5e6 * 0.005);
}

// A friction that keeps rising (0.1 per unit strain: 0.03 per window) is not steady,
// however long the run; nor is a steady friction with a porosity still dilating.
TEST(SteadyState, DoesNotStopOnARamp) {
  const Series ramp =
      make([](double g) { return 0.3 + 0.1 * g; }, [](double) { return 0.43; }, 2.0, 1000, 4);
  EXPECT_FALSE(test_steady_state(ramp.strain, ramp.mu, ramp.n, ramp.tau, {}).steady);
  const Series dilating =
      make([](double) { return 0.38; }, [](double g) { return 0.40 + 0.03 * g; }, 2.0, 1000, 5);
  EXPECT_FALSE(
      test_steady_state(dilating.strain, dilating.mu, dilating.n, dilating.tau, {}).steady);
}

// Not before min_strain, and not before the window is covered.
TEST(SteadyState, WaitsForMinimumStrainAndWindow) {
  const Series flat = make([](double) { return 0.38; }, [](double) { return 0.43; }, 0.25, 100, 6);
  EXPECT_FALSE(test_steady_state(flat.strain, flat.mu, flat.n, flat.tau, {}).steady); // < 0.3
  SteadyStateParams p;
  p.min_strain = 0.1;
  p.window = 0.3; // longer than the whole record
  EXPECT_FALSE(test_steady_state(flat.strain, flat.mu, flat.n, flat.tau, p).steady);
  p.window = 0.2;
  EXPECT_TRUE(test_steady_state(flat.strain, flat.mu, flat.n, flat.tau, p).steady);
}
