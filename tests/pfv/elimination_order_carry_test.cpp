// The elimination order carried across a remesh (pfv/elimination_order_carry.*): a
// remesh reuses the previous mesh's fill-reducing order instead of running METIS,
// which is only worth it while the carried order's factor stays as sparse as a
// fresh METIS ordering's.
#include "packings.hpp"
#include "pfv/elimination_order_carry.hpp"
#include "pfv/periodic_triangulation.hpp"
#include "pfv/pore_network_builder.hpp"
#include "pfv/pressure_solver.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <unordered_set>

namespace gouge::pfv {
namespace {

const Scene& packing() {
  static const Scene s = [] {
    testing::RandomPackingSpec spec;
    spec.count = 1500;
    spec.cell = 1.1e-3;
    return testing::random_packing(spec);
  }();
  return s;
}

/// Factor non-zeros of the network's pressure system (bottom plate imposed), by METIS
/// or by `order`; `rank` receives the factor's elimination order per cell.
double factor_size(const PoreNetwork& net, std::span<const double> order,
                   std::vector<double>* rank = nullptr) {
  std::vector<double> storage(net.cell_count());
  for (std::size_t c = 0; c < storage.size(); ++c)
    storage[c] = net.fluid_volume[c] / (2.2e9 * 2.7e-8);
  PressureSolver solver;
  solver.prepare(net, storage, {true, false}, -1, nullptr, nullptr, nullptr, order);
  if (rank) *rank = solver.elimination_order();
  return solver.factor_nonzeros();
}

std::vector<double> finite_ranks(std::vector<double> r) {
  for (double& x : r)
    if (x < 0) x = std::nan("");
  return r;
}

// On the same mesh every cell is kept, so the carried ranks sort the unknowns as the
// old ones did: the factor is the one METIS gave, non-zero for non-zero.
TEST(EliminationOrderCarry, SameMeshKeepsTheOrder) {
  const Scene& s = packing();
  const PoreNetwork net = build_pore_network(mesh_frame_of(s), {});
  std::vector<double> rank;
  const double metis = factor_size(net, {}, &rank);
  rank = finite_ranks(rank);
  const std::vector<double> carried = carry_elimination_order(net, rank, net);
  for (std::size_t c = 0; c < net.cell_count(); ++c) {
    if (!std::isfinite(rank[c])) continue; // a known cell: no unknown to order
    ASSERT_TRUE(std::isfinite(carried[c])) << "cell " << c;
    for (std::size_t d = 0; d < net.cell_count(); d += 97) {
      if (std::isfinite(rank[d])) {
        ASSERT_EQ(rank[c] < rank[d], carried[c] < carried[d]);
      }
    }
  }
  EXPECT_EQ(factor_size(net, carried), metis);
}

// The elimination tree puts every node below its parent and covers each cell's
// lower neighbours: a neighbour's chain of parents reaches the node (Liu's property
// of the tree of a symmetric factor).
TEST(EliminationOrderCarry, TreeParentsRankAboveChildrenAndReachNeighbours) {
  const Scene& s = packing();
  const PoreNetwork net = build_pore_network(mesh_frame_of(s), {});
  std::vector<double> rank;
  factor_size(net, {}, &rank);
  rank = finite_ranks(rank);
  const EliminationTree tree = elimination_tree(net, rank);
  const auto n = static_cast<std::int64_t>(tree.cell_at.size());
  std::vector<std::int64_t> position(net.cell_count(), -1);
  for (std::int64_t k = 0; k < n; ++k) {
    position[tree.cell_at[k]] = k;
    ASSERT_TRUE(tree.parent[k] == -1 || tree.parent[k] > k);
  }
  for (std::int64_t k = 0; k < n; ++k)
    for (int f = 0; f < 4; ++f) {
      std::int64_t i = position[net.cell_across(tree.cell_at[k], f)];
      if (i < 0 || i >= k) continue;
      while (i != -1 && i < k)
        i = tree.parent[i];
      ASSERT_EQ(i, k) << "neighbour of node " << k << " not below it in the tree";
    }
}

/// Moves every `stride`-th sphere by `fraction` of its radius (random directions),
/// rebuilds the mesh, and returns the carried order's factor non-zeros over a fresh
/// METIS ordering's on the new mesh; `new_cells` receives how many cells are new.
double rearranged_fill_ratio(std::size_t stride, double fraction, std::size_t* new_cells) {
  Scene s = packing();
  const PoreNetwork old_net = build_pore_network(mesh_frame_of(s), {});
  std::vector<double> rank;
  factor_size(old_net, {}, &rank);
  rank = finite_ranks(rank);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t p = 0; p < s.particles.size(); p += stride)
    s.particles.position[p] += fraction * s.particles.radius[p] * Vec3(u(rng), u(rng), u(rng));
  const PoreNetwork net = build_pore_network(mesh_frame_of(s), {});
  const std::vector<double> carried = carry_elimination_order(old_net, rank, net);
  std::unordered_set<CellKey, CellKeyHash> old_keys;
  for (const auto& cell : old_net.topology.cells)
    old_keys.insert(periodic_cell_key(cell));
  *new_cells = 0;
  for (std::size_t c = 0; c < net.cell_count(); ++c) {
    EXPECT_TRUE(std::isfinite(carried[c])) << "cell " << c << " not placed";
    *new_cells += old_keys.count(periodic_cell_key(net.topology.cells[c])) == 0;
  }
  const double metis = factor_size(net, {});
  const double given = factor_size(net, carried);
  std::printf("%zu of %zu cells new; factor non-zeros: carried %.4g, METIS %.4g (ratio %.3f)\n",
              *new_cells, net.cell_count(), given, metis, given / metis);
  return given / metis;
}

// After a local rearrangement (1% of the spheres moved by a fifth of a radius, which
// flips isolated tetrahedra) the carried order's factor stays within 5% of a fresh
// METIS ordering's. Placing each new cell next to its lowest-ranked neighbour instead
// (the rule before) joined subtrees of the nested dissection: 1.22 times here, and 1.4
// times METIS's flops on the paper packing after 26 flipped cells of 72,311.
TEST(EliminationOrderCarry, RearrangedMeshKeepsTheFill) {
  std::size_t fresh = 0;
  const double ratio = rearranged_fill_ratio(100, 0.2, &fresh);
  EXPECT_GT(fresh, 0u) << "the moves must change the mesh";
  EXPECT_LT(ratio, 1.05);
}

// A stronger one (every tenth sphere moved by half a radius: 9% of the cells new, in
// clusters of adjacent new cells, as fast slip makes between remeshes): each cluster
// must end up on one root path of the old tree. Anchoring each new cell at its own kept
// neighbours' common ancestor only gave 1.81 times METIS's non-zeros here (and 1.1–2.4
// times its flops on the paper packing in fast slip); lifting adjacent new cells to a
// common ancestor gives 1.14. So many new cells enlarge the separators they join,
// which is what the flops guard in CholeskyFactor (METIS again past 1.15) is for.
TEST(EliminationOrderCarry, ClustersOfNewCellsKeepTheFill) {
  std::size_t fresh = 0;
  const double ratio = rearranged_fill_ratio(10, 0.5, &fresh);
  EXPECT_GT(fresh, 500u) << "the moves must make clusters of new cells";
  EXPECT_LT(ratio, 1.25);
}

} // namespace
} // namespace gouge::pfv
