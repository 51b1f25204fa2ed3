// gouge-generate on the paper config: count, diameter range, a uniform law, no overlaps.
#include "core/scene.hpp"
#include "io/checkpoint.hpp"
#include "../support/stage_runner.hpp"

#include <algorithm>
#include <gtest/gtest.h>

using namespace gouge;
using namespace gouge::testing;

TEST(Generate, PaperSampleIsUniformAndOverlapFree) {
  const auto dir = scratch_dir("generate-paper");
  const auto out = (dir / "generate.h5").string();
  const RunResult r = run_program(
      "generate", "--config " + source_path("configs/paper.toml") + " --out " + out, dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  CheckpointInfo info;
  const Scene s = read_checkpoint(out, &info, {"generate"});
  const auto& P = s.particles;
  ASSERT_EQ(P.size(), 12000u);
  const double dmin = 0.066e-3, dmax = 0.133e-3;
  std::vector<double> d;
  for (double r : P.radius) {
    EXPECT_GE(2 * r, dmin);
    EXPECT_LE(2 * r, dmax);
    d.push_back(2 * r);
  }
  // Kolmogorov-Smirnov against the uniform law on [dmin, dmax]: at 5% the critical
  // distance is 1.358 / sqrt(N) (asymptotic); a correct sampler fails it 1 time in 20
  // seeds, and this seed is fixed, so the test is deterministic.
  std::sort(d.begin(), d.end());
  double D = 0;
  const double n = static_cast<double>(d.size());
  for (std::size_t k = 0; k < d.size(); ++k) {
    const double F = (d[k] - dmin) / (dmax - dmin);
    D = std::max({D, (k + 1) / n - F, F - k / n});
  }
  EXPECT_LT(D, 1.358 / std::sqrt(n)) << "KS distance";
  // No overlaps, periodic images included (all pairs; 7.2e7 distance tests).
  std::int64_t overlaps = 0;
  for (std::size_t i = 0; i < P.size(); ++i)
    for (std::size_t j = i + 1; j < P.size(); ++j) {
      const double reach = P.radius[i] + P.radius[j];
      if (s.cell.shortest(P.position[j] - P.position[i]).squaredNorm() < reach * reach) ++overlaps;
    }
  EXPECT_EQ(overlaps, 0);
  // Inside the plates.
  for (std::size_t p = 0; p < P.size(); ++p) {
    EXPECT_GE(P.position[p].y() - P.radius[p], s.plates[kBottom].position.y());
    EXPECT_LE(P.position[p].y() + P.radius[p], s.plates[kTop].position.y());
  }
  std::printf("12000 spheres, KS D = %.4f (critical %.4f), overlaps = %lld\n", D,
              1.358 / std::sqrt(n), static_cast<long long>(overlaps));
}
