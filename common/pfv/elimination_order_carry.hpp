// Carrying a factor's elimination order from one pore mesh to the next, so that a
// remesh reuses the previous fill-reducing ordering instead of running METIS (the
// symbolic analysis then costs a few hundredths of a second instead of half a second).
#pragma once

#include "pfv/pore_network.hpp"

#include <span>
#include <vector>

namespace gouge::pfv {

/// Per cell of `new_network`, a rank for elimination (NaN: none found), from the
/// ranks `old_rank` of the cells of `old_network` (NaN for a known cell).
///
/// A cell of both meshes (same periodic vertex set) keeps its rank. A new cell is
/// placed just before the lowest common ancestor, in the old order's elimination
/// tree, of its kept neighbours: after every one of them, inside the separator that
/// already divides them. Adjacent new cells not on one root path of the tree are
/// lifted to their common ancestor until every pair is. Placing a new cell next to
/// one neighbour instead (before another neighbour's separator) joins two subtrees of
/// the nested dissection: it made the factor's flops 1.4 times METIS's after a
/// 48-step flip of 26 of 72,311 cells on the paper packing. A cell with no kept cell
/// in its cluster goes after every old cell.
std::vector<double> carry_elimination_order(const PoreNetwork& old_network,
                                            std::span<const double> old_rank,
                                            const PoreNetwork& new_network);

/// The elimination tree of the ranked cells of `network` in rank order (Liu's
/// algorithm on the cells' adjacency through throats): parent[k] is the position
/// of node k's parent, -1 at a root; cell_at[k] is the cell at position k.
struct EliminationTree {
  std::vector<std::size_t> cell_at;
  std::vector<std::int64_t> parent;
};
EliminationTree elimination_tree(const PoreNetwork& network, std::span<const double> rank);

} // namespace gouge::pfv
