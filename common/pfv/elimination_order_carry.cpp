#include "pfv/elimination_order_carry.hpp"

#include "pfv/periodic_triangulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <unordered_map>

namespace gouge::pfv {

namespace {

/// The cell across facet f of cell c (c itself across a facet on a plate or a small period).
std::size_t cell_across(const PoreNetwork& net, std::size_t c, int f) {
  const std::int32_t e = net.cell_throat[c][f];
  return static_cast<std::size_t>(net.throat_cells[e / 2][1 - (e & 1)]);
}

/// The passes that place cells with no ranked neighbour next to a placed one.
constexpr int kPlacementPasses = 4;

} // namespace

EliminationTree elimination_tree(const PoreNetwork& net, std::span<const double> rank) {
  EliminationTree tree;
  for (std::size_t c = 0; c < net.cell_count(); ++c)
    if (std::isfinite(rank[c])) tree.cell_at.push_back(c);
  std::stable_sort(tree.cell_at.begin(), tree.cell_at.end(),
                   [&](std::size_t a, std::size_t b) { return rank[a] < rank[b]; });
  const auto n = static_cast<std::int64_t>(tree.cell_at.size());
  std::vector<std::int64_t> position(net.cell_count(), -1);
  for (std::int64_t k = 0; k < n; ++k)
    position[tree.cell_at[k]] = k;
  // Liu's algorithm: for each node k, each lower neighbour's root (with path
  // compression through `ancestor`) becomes a child of k.
  tree.parent.assign(n, -1);
  std::vector<std::int64_t> ancestor(n, -1);
  for (std::int64_t k = 0; k < n; ++k) {
    const std::size_t c = tree.cell_at[k];
    for (int f = 0; f < 4; ++f) {
      std::int64_t i = position[cell_across(net, c, f)];
      if (i < 0 || i >= k) continue;
      while (ancestor[i] != -1 && ancestor[i] != k) {
        const std::int64_t next = ancestor[i];
        ancestor[i] = k;
        i = next;
      }
      if (ancestor[i] == -1) {
        ancestor[i] = k;
        tree.parent[i] = k;
      }
    }
  }
  return tree;
}

std::vector<double> carry_elimination_order(const PoreNetwork& old_net,
                                            std::span<const double> old_rank,
                                            const PoreNetwork& net) {
  const std::size_t nc = net.cell_count();
  const double none = std::numeric_limits<double>::quiet_NaN();
  const EliminationTree tree = elimination_tree(old_net, old_rank);
  std::unordered_map<CellKey, std::int64_t, CellKeyHash> kept; // key -> old tree position
  kept.reserve(tree.cell_at.size());
  for (std::size_t k = 0; k < tree.cell_at.size(); ++k)
    kept.emplace(periodic_cell_key(old_net.topology.cells[tree.cell_at[k]]),
                 static_cast<std::int64_t>(k));
  std::vector<std::int64_t> position(nc, -1);
  std::vector<double> rank(nc, none);
  for (std::size_t c = 0; c < nc; ++c) {
    const auto it = kept.find(periodic_cell_key(net.topology.cells[c]));
    if (it == kept.end()) continue;
    position[c] = it->second;
    rank[c] = static_cast<double>(it->second);
  }
  // A new cell goes just before the lowest common ancestor of its kept
  // neighbours (parents rank above their children, so the lower of two nodes
  // climbs until they meet).
  std::vector<double> placed = rank; // ranks are old tree positions from here on
  for (std::size_t c = 0; c < nc; ++c) {
    if (position[c] >= 0) continue;
    std::int64_t lca = -1;
    for (int f = 0; f < 4; ++f) {
      std::int64_t k = position[cell_across(net, c, f)];
      if (k < 0) continue;
      if (lca < 0) {
        lca = k;
        continue;
      }
      while (k != lca && k >= 0 && lca >= 0) {
        if (k < lca)
          k = tree.parent[k];
        else
          lca = tree.parent[lca];
      }
      if (k < 0 || lca < 0) { // different trees: after both roots
        lca = -2;
        break;
      }
    }
    if (lca >= 0)
      placed[c] = static_cast<double>(lca) - 0.5;
    else if (lca == -2)
      placed[c] = static_cast<double>(tree.cell_at.size());
  }
  // The rest go after their highest placed neighbour.
  for (int pass = 0; pass < kPlacementPasses; ++pass) {
    std::vector<double> next = placed;
    for (std::size_t c = 0; c < nc; ++c) {
      if (std::isfinite(placed[c])) continue;
      for (int f = 0; f < 4; ++f) {
        const double r = placed[cell_across(net, c, f)];
        if (std::isfinite(r) && !(next[c] >= r + 0.25)) next[c] = r + 0.25;
      }
    }
    placed.swap(next);
  }
  return placed;
}

} // namespace gouge::pfv
