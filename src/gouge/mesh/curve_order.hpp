// Renumbering a body's nodes and elements so that neighbours in space are neighbours in memory
// (docs/performance.md, "Plates along a space-filling curve"). An element kernel then
// reads its nodes from cache lines its predecessor has just read, and the contacts of a target,
// whose candidates are near it in space, read records near each other.
#pragma once

#include <cstdint>
#include <vector>

#include "gouge/mesh/mesh.hpp"

namespace gouge {

// Position of cell (x, y) of a 2^bits x 2^bits grid along the Hilbert curve that starts at cell
// (0, 0) and ends at cell (2^bits - 1, 0); bits in [1, 31], x and y below 2^bits. Cells next to each
// other along the curve share an edge.
std::uint64_t hilbert_index(std::uint32_t x, std::uint32_t y, int bits);

// The order of `points` along a Hilbert curve over their bounding square (2^16 cells a side):
// result[k] is the index in `points` of the k-th point. Points in one cell keep their order.
std::vector<Index> hilbert_order(const std::vector<Vec2>& points);

// Renumbers the body's elements along a Hilbert curve through their centroids (3-node and 6-node
// lists each), then its nodes in the order the elements first use them (nodes no element uses
// last, in their order). The geometry, the elements' local node order (so their orientation) and
// the order within each node set and edge set are kept (a list such as a plate's sensors stays in
// its order; a set that was sorted by node number is then no longer sorted).
// With reverse, along the curve backwards (from its end at the bounding square's lower right).
void order_along_curve(BodyMesh& body, bool reverse = false);

}  // namespace gouge
