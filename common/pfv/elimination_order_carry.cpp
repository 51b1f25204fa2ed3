#include "pfv/elimination_order_carry.hpp"

#include "pfv/periodic_triangulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace gouge::pfv {

namespace {

/// Sweeps over the new cells that settle their anchors (a few suffice; a cell still
/// unsettled after them only costs fill, which the factor's flops guard catches).
constexpr int kPlacementSweeps = 64;

/// An anchor above every root of the tree (after every old cell).
constexpr std::int64_t kAboveAll = -2;

/// Ancestor tests and common ancestors in an elimination tree (parent above child).
/// In a postorder (CHOLMOD's orders are) node k's subtree is the range [low_k, k],
/// so a test is two comparisons; otherwise it climbs the parents.
class TreeAncestry {
public:
  explicit TreeAncestry(const std::vector<std::int64_t>& parent) : parent_(parent) {
    const auto n = static_cast<std::int64_t>(parent.size());
    low_.resize(n);
    std::vector<std::int64_t> size(n, 1);
    for (std::int64_t k = 0; k < n; ++k)
      low_[k] = k;
    for (std::int64_t k = 0; k < n; ++k)
      if (parent[k] >= 0) {
        size[parent[k]] += size[k];
        low_[parent[k]] = std::min(low_[parent[k]], low_[k]);
      }
    postorder_ = true;
    for (std::int64_t k = 0; k < n && postorder_; ++k)
      postorder_ = low_[k] == k - size[k] + 1;
  }
  /// Whether a is b or one of b's ancestors (kAboveAll is above everything).
  bool above(std::int64_t a, std::int64_t b) const {
    if (a == kAboveAll) return true;
    if (b == kAboveAll) return false;
    if (postorder_) return low_[a] <= b && b <= a;
    while (b >= 0 && b < a)
      b = parent_[b];
    return b == a;
  }
  bool on_one_path(std::int64_t a, std::int64_t b) const { return above(a, b) || above(b, a); }
  /// The lowest common ancestor, or kAboveAll when a and b are in different trees.
  std::int64_t common(std::int64_t a, std::int64_t b) const {
    if (a > b) std::swap(a, b);
    while (a >= 0 && !above(a, b))
      a = parent_[a];
    return a >= 0 ? a : kAboveAll;
  }

private:
  const std::vector<std::int64_t>& parent_;
  std::vector<std::int64_t> low_;
  bool postorder_ = false;
};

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
      std::int64_t i = position[net.cell_across(c, f)];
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
  // Cells of the old mesh without a rank were known (imposed pressure): outside the
  // matrix, so their adjacency creates no fill.
  constexpr std::int64_t kWasKnown = -3;
  for (std::size_t c = 0; c < old_net.cell_count(); ++c)
    if (!std::isfinite(old_rank[c]))
      kept.emplace(periodic_cell_key(old_net.topology.cells[c]), kWasKnown);
  std::vector<std::int64_t> position(nc, -1);
  std::vector<double> rank(nc, none);
  std::vector<bool> was_known(nc, false);
  for (std::size_t c = 0; c < nc; ++c) {
    const auto it = kept.find(periodic_cell_key(net.topology.cells[c]));
    if (it == kept.end()) continue;
    if (it->second == kWasKnown) {
      was_known[c] = true;
      continue;
    }
    position[c] = it->second;
    rank[c] = static_cast<double>(it->second);
  }
  // Each new cell is anchored at a node of the old tree and goes just before it: at first
  // the lowest common ancestor of its kept neighbours. Two adjacent new cells must then
  // lie on one root path (else their edge joins two subtrees): while some pair does not,
  // both move up to their common ancestor. Anchors only climb, so this ends.
  const auto n = static_cast<std::int64_t>(tree.cell_at.size());
  const TreeAncestry ancestry(tree.parent);
  constexpr std::int64_t kNone = -1; // no anchor yet
  std::vector<std::int64_t> anchor(nc, kNone);
  std::vector<std::size_t> fresh; // the new cells
  for (std::size_t c = 0; c < nc; ++c) {
    if (position[c] >= 0) continue;
    fresh.push_back(c);
    for (int f = 0; f < 4; ++f) {
      const std::int64_t k = position[net.cell_across(c, f)];
      if (k >= 0) anchor[c] = anchor[c] == kNone ? k : ancestry.common(anchor[c], k);
    }
  }
  for (int sweep = 0; sweep < kPlacementSweeps; ++sweep) {
    bool moved = false;
    for (std::size_t c : fresh) {
      if (was_known[c]) continue;
      for (int f = 0; f < 4; ++f) {
        const std::size_t d = net.cell_across(c, f);
        if (position[d] >= 0 || was_known[d] || d == c || anchor[d] == kNone) continue;
        if (anchor[c] == kNone) {
          anchor[c] = anchor[d];
          moved = true;
        } else if (!ancestry.on_one_path(anchor[c], anchor[d])) {
          anchor[c] = anchor[d] = ancestry.common(anchor[c], anchor[d]);
          moved = true;
        }
      }
    }
    if (!moved) break;
  }
  std::vector<double> placed = rank; // ranks are old tree positions from here on
  for (std::size_t c : fresh)
    placed[c] = anchor[c] >= 0 ? static_cast<double>(anchor[c]) - 0.5 : static_cast<double>(n);
  // (kNone left: a cluster of new cells with no ranked cell around, after every old cell too.)
  return placed;
}

} // namespace gouge::pfv
