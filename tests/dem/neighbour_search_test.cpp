// The Verlet list's rebuild test (dem/neighbour_search.*): a pair left out of the list
// had a gap of at least the skin when it was built, so the list stays complete while
// no two bodies have moved the skin between them; it is rebuilt once the two largest
// displacements add up to it.
#include "core/parallel.hpp"
#include "dem/neighbour_search.hpp"
#include "packings.hpp"
#include "two_sphere_scene.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <omp.h>
#include <random>

using namespace gouge;

namespace {

using PairList = std::vector<std::pair<std::int32_t, std::int32_t>>;

/// The list build promises, by brute force over all pairs: for each particle i in order,
/// the plates within the skin (top, then bottom; not its own plate when glued), then
/// every j > i within the skin in increasing order (not when both are glued to one
/// plate), by the build's own test: |d|² < (r_i + r_j + skin)² (1 + 1e-10) on the
/// shortest image.
PairList brute_force_list(const Scene& s, double skin) {
  const auto& P = s.particles;
  const std::int32_t n = static_cast<std::int32_t>(P.size());
  const Vec3 inverse = s.cell.inverse_size();
  const double y_bottom = s.plates[kBottom].position.y(), y_top = s.plates[kTop].position.y();
  PairList list;
  for (std::int32_t i = 0; i < n; ++i) {
    const Vec3& xi = P.position[i];
    if (P.group[i] != 2 && y_top - xi.y() - P.radius[i] < skin)
      list.emplace_back(i, kTopPlateIndex);
    if (P.group[i] != 1 && xi.y() - P.radius[i] - y_bottom < skin)
      list.emplace_back(i, kBottomPlateIndex);
    for (std::int32_t j = i + 1; j < n; ++j) {
      if (P.group[i] != 0 && P.group[i] == P.group[j]) continue;
      const Vec3 d = s.cell.shortest(P.position[j] - xi, inverse);
      const double reach = P.radius[i] + P.radius[j] + skin;
      if ((d.x() * d.x() + d.y() * d.y()) + d.z() * d.z() < reach * reach * (1 + 1e-10))
        list.emplace_back(i, j);
    }
  }
  return list;
}

/// Glues the spheres in the lowest and the highest fifth of the layer to their plates.
void glue_ends(Scene& s) {
  const double y0 = s.plates[kBottom].position.y(), y1 = s.plates[kTop].position.y();
  for (std::size_t p = 0; p < s.particles.size(); ++p) {
    const double h = (s.particles.position[p].y() - y0) / (y1 - y0);
    s.particles.group[p] = h < 0.2 ? 1 : h > 0.8 ? 2 : 0;
  }
}

// Two spheres 1.2 skins apart (not a candidate pair): one moving 0.55 skin toward the
// other does not need a rebuild (the rule before, half the skin per body, did), the
// other then moving 0.46 skin does (1.01 skins between them), and the gap is still
// 0.19 skin, so no contact was missed.
TEST(NeighbourSearch, RebuildsWhenTwoDisplacementsAddUpToTheSkin) {
  const double r = 5e-5, skin = 0.15 * r;
  Scene s = gouge::testing::two_spheres(r, r, Vec3(1e-3, 5e-3, 5e-3),
                                        Vec3(1e-3 + 2 * r + 1.2 * skin, 5e-3, 5e-3));
  NeighbourSearch search({skin});
  PairList pairs;
  search.build(s, pairs);
  EXPECT_TRUE(pairs.empty());
  s.particles.position[0].x() += 0.55 * skin;
  EXPECT_FALSE(search.needs_rebuild(s));
  s.particles.position[1].x() -= 0.46 * skin;
  EXPECT_TRUE(search.needs_rebuild(s));
}

// The same with a plate: a sphere 1.2 skins below the top plate moving 0.6 skin up and
// the plate 0.3 skin down need no rebuild; the plate moving 0.15 skin more does.
TEST(NeighbourSearch, PlateDisplacementsCountAsBodies) {
  const double r = 5e-5, skin = 0.15 * r;
  Scene s = gouge::testing::two_spheres(r, r, Vec3(1e-3, 5e-3, 5e-3), Vec3(5e-3, 5e-3, 5e-3));
  s.plates[kTop].position.y() = 5e-3 + r + 1.2 * skin;
  NeighbourSearch search({skin});
  PairList pairs;
  search.build(s, pairs);
  EXPECT_TRUE(pairs.empty());
  s.particles.position[0].y() += 0.6 * skin;
  s.plates[kTop].position.y() -= 0.3 * skin;
  EXPECT_FALSE(search.needs_rebuild(s));
  s.plates[kTop].position.y() -= 0.15 * skin;
  EXPECT_TRUE(search.needs_rebuild(s));
}

// The build tests each pair once, from the sphere in the lower bin of its grid, and along
// x and z the grid wraps round the periodic cell. On cells 1, 2, 3 and 5 bins wide (the
// bin is a largest diameter plus the skin, 0.14 mm here), where a bin's neighbours along
// an axis repeat or wrap, the list must be the brute-force one, pair for pair and in order,
// with glued spheres in it. Then on 4,352 jittered lattice spheres (above the default
// min_parallel_items, so two threads really split the search) the list must be the same
// on one and two threads and again the brute-force one.
TEST(NeighbourSearch, BuildListsEveryPairWithinTheSkinOnceAndInOrderOnAnyGrid) {
  for (const double cell : {0.2e-3, 0.35e-3, 0.45e-3, 0.8e-3}) {
    gouge::pfv::testing::RandomPackingSpec spec;
    spec.cell = cell;
    spec.count = std::max(40, static_cast<int>(400 * std::pow(cell / 0.8e-3, 2)));
    Scene s = gouge::pfv::testing::random_packing(spec);
    glue_ends(s);
    double rmin = 1;
    for (double r : s.particles.radius)
      rmin = std::min(rmin, r);
    const double skin = 0.15 * rmin;
    NeighbourSearch search({skin});
    PairList pairs;
    search.build(s, pairs);
    const PairList expected = brute_force_list(s, skin);
    ASSERT_GT(expected.size(), s.particles.size()) << "cell " << cell;
    EXPECT_EQ(pairs, expected) << "cell " << cell << " m, " << s.particles.size() << " spheres";
  }

  const double r = 1e-4;
  Scene s = gouge::pfv::testing::cubic_lattice(17, 16, 16, r, 2 * r);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t p = 0; p < s.particles.size(); ++p) {
    s.particles.radius[p] = r * (1 + 0.04 * u(rng));
    s.particles.position[p] =
        s.cell.wrap(s.particles.position[p] + 0.05 * r * Vec3(u(rng), u(rng), u(rng)));
  }
  glue_ends(s);
  ASSERT_GE(static_cast<std::ptrdiff_t>(s.particles.size()), min_parallel_items());
  const double skin = 0.15 * 0.96 * r;
  PairList on_one, on_two;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  NeighbourSearch({skin}).build(s, on_one);
  omp_set_num_threads(2);
  NeighbourSearch({skin}).build(s, on_two);
  omp_set_num_threads(threads);
  EXPECT_EQ(on_one, on_two);
  EXPECT_EQ(on_one, brute_force_list(s, skin));
}

// On a dense random packing, adversarial moves: a pair left out of the list (gap 1-1.5
// skins) driven straight at each other by 0.6-1.4 times their gap in all, split at
// random between the two (as a ringing rattler and a neighbour do), the rest of the
// spheres by up to 0.05 skin. Whenever the test says no rebuild is needed, every
// touching pair at the new positions is in the list (brute force over all pairs,
// periodic images included). Some such trials must have a sphere beyond half the
// skin (the case the rule before rebuilt for) and some must have closed their gap
// (the case a test with too loose a threshold misses).
TEST(NeighbourSearch, ListStaysCompleteUntilTheTestAsksForARebuild) {
  gouge::pfv::testing::RandomPackingSpec spec;
  spec.count = 400;
  const Scene start = gouge::pfv::testing::random_packing(spec);
  double rmin = 1;
  for (double r : start.particles.radius)
    rmin = std::min(rmin, r);
  const double skin = 0.15 * rmin;
  const std::size_t n = start.particles.size();
  auto gap_of = [](const Scene& s, std::size_t i, std::size_t j) {
    return s.cell.shortest(s.particles.position[j] - s.particles.position[i]).norm() -
           s.particles.radius[i] - s.particles.radius[j];
  };
  // The left-out pairs the trials drive together.
  std::vector<std::pair<std::size_t, std::size_t>> near_misses;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double g = gap_of(start, i, j);
      if (g >= skin && g < 1.5 * skin) near_misses.emplace_back(i, j);
    }
  ASSERT_GT(near_misses.size(), 50u);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1, 1), share(0, 1), closing(0.6, 1.4);
  int kept = 0, beyond_half_skin = 0, would_touch = 0;
  for (int trial = 0; trial < 100; ++trial) {
    Scene s = start;
    NeighbourSearch search({skin});
    PairList pairs;
    search.build(s, pairs);
    const auto [i, j] = near_misses[(trial * 7919) % near_misses.size()];
    const Vec3 towards_j = s.cell.shortest(s.particles.position[j] - s.particles.position[i]);
    const Vec3 e = towards_j / towards_j.norm();
    const double total = closing(rng) * gap_of(s, i, j), a = share(rng) * total;
    for (std::size_t p = 0; p < n; ++p)
      s.particles.position[p] += 0.05 * skin * Vec3(u(rng), u(rng), u(rng)) / std::sqrt(3.0);
    s.particles.position[i] += a * e;
    s.particles.position[j] -= (total - a) * e;
    if (search.needs_rebuild(s)) continue;
    ++kept;
    if (std::max(a, total - a) > 0.5 * skin) ++beyond_half_skin;
    if (gap_of(s, i, j) < 0) ++would_touch;
    for (std::size_t p = 0; p < n; ++p)
      for (std::size_t q = p + 1; q < n; ++q) {
        if (gap_of(s, p, q) >= 0) continue;
        const std::pair<std::int32_t, std::int32_t> key(static_cast<std::int32_t>(p),
                                                        static_cast<std::int32_t>(q));
        ASSERT_TRUE(std::binary_search(pairs.begin(), pairs.end(), key))
            << "trial " << trial << ": touching pair " << p << "-" << q << " not in the list";
      }
  }
  std::printf("%d of 100 trials kept the list, %d with a sphere beyond half the skin, %d with "
              "the driven pair touching\n",
              kept, beyond_half_skin, would_touch);
  EXPECT_GE(beyond_half_skin, 5);
  EXPECT_EQ(would_touch, 0);
}

} // namespace
