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

namespace {
/// A post-peak record: 0.38 + 0.1 exp(−γ/0.1) plus an AR(1) fluctuation of standard
/// deviation 0.015 and a correlation of 0.9 per row (about 10 rows, as a sheared layer's
/// friction swings), 901 rows to γ 0.9.
Series post_peak_record(std::uint64_t seed) {
  Random rng(seed);
  Series s;
  double swing = 0;
  const double kick = 0.015 * std::sqrt(1 - 0.9 * 0.9) * std::sqrt(12.0); // uniform's sd
  for (int k = 0; k <= 900; ++k) {
    const double g = 0.9 * k / 900;
    swing = 0.9 * swing + kick * (rng.uniform() - 0.5);
    s.strain.push_back(g);
    s.mu.push_back(0.38 + 0.1 * std::exp(-g / 0.1) + swing);
    s.n.push_back(0.43);
    s.tau.push_back(5e6 * s.mu.back());
  }
  return s;
}

/// The first `rows` rows of a record.
Series prefix(const Series& s, std::size_t rows) {
  auto cut = [&](const std::vector<double>& v) {
    return std::vector<double>(v.begin(), v.begin() + std::ptrdiff_t(rows));
  };
  return {cut(s.strain), cut(s.mu), cut(s.n), cut(s.tau)};
}

/// The rows up to the stop when the record is fed one row at a time, as the shear stage
/// does; 0 when it does not stop.
std::size_t rows_to_stop(const Series& s, SteadyStop& stop) {
  for (std::size_t rows = 1; rows <= s.strain.size(); ++rows) {
    const Series p = prefix(s, rows);
    if (stop.update(p.strain, p.mu, p.n, p.tau)) return rows;
  }
  return 0;
}

/// (μ_last − mean) / std of the window at the stop, NaN when no row came within the band.
double deviation_at_stop(std::uint64_t seed, double stop_band) {
  SteadyStateParams p;
  p.stop_band = stop_band;
  SteadyStop stop(p);
  const Series s = post_peak_record(seed);
  const std::size_t rows = rows_to_stop(s, stop);
  if (rows == 0 || stop.band_missed()) return NAN;
  const Series at = prefix(s, rows);
  return test_steady_state(at.strain, at.mu, at.n, at.tau, p).last_friction_deviation;
}
} // namespace

// Stopped on the first steady row, a post-peak record ends on a rising swing more often
// than not: the trend test passes when the window's slope comes up through −tolerance,
// and a high last row raises the slope. Over these 400 seeds the mean deviation at the
// stop is +0.24 standard deviations (a sample sd of 0.8 per run: a standard error of
// 0.04). Without the mechanism it would be 0 ± 0.04, so a mean above +0.15 (about four
// standard errors above 0) says it is there. (The sheared
// layers of the validation runs, whose swings rise slowly and drop fast, show more: 11 of
// 13 positive, +0.6 on average.) With stop_band 0.25 every stop is within the band by
// construction, and the mean lies within ±0.05 of zero (standard error 0.007).
TEST(SteadyState, StopBandStartsFromAStateOfMeanStrength) {
  double first_steady = 0, banded = 0;
  int n_first = 0, n_banded = 0;
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    if (const double d = deviation_at_stop(seed, 0); std::isfinite(d)) {
      first_steady += d;
      ++n_first;
    }
    if (const double d = deviation_at_stop(seed, 0.25); std::isfinite(d)) {
      EXPECT_LE(std::abs(d), 0.25) << "seed " << seed;
      banded += d;
      ++n_banded;
    }
  }
  ASSERT_GE(n_first, 390);
  ASSERT_GE(n_banded, 390);
  EXPECT_GT(first_steady / n_first, 0.15);
  EXPECT_NEAR(banded / n_banded, 0.0, 0.05);
}

// A resumed shear builds a new SteadyStop and feeds it the whole record at once: it finds
// the same first steady row, and the stop on the same row (not on an earlier one, not
// one later), so a resumed run ends where the uninterrupted one does.
TEST(SteadyState, AResumedRecordStopsOnTheSameRow) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Series s = post_peak_record(seed);
    SteadyStop row_by_row(SteadyStateParams{});
    const std::size_t rows = rows_to_stop(s, row_by_row);
    ASSERT_GT(rows, 1u) << "seed " << seed;
    const Series before = prefix(s, rows - 1), at = prefix(s, rows);
    SteadyStop resumed_before(SteadyStateParams{}), resumed_at(SteadyStateParams{});
    EXPECT_FALSE(resumed_before.update(before.strain, before.mu, before.n, before.tau)) << seed;
    EXPECT_TRUE(resumed_at.update(at.strain, at.mu, at.n, at.tau)) << seed;
    EXPECT_EQ(resumed_at.first_steady_strain(), row_by_row.first_steady_strain()) << seed;
  }
}
