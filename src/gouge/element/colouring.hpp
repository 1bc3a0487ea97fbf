// Greedy element colouring: no two elements of one colour share a node, so each colour's force
// scatter can run in parallel without races, and the sum at every node is taken in the same order
// whatever the number of threads (bitwise-reproducible element forces).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "gouge/element/node_view.hpp"
#include "gouge/mesh/mesh.hpp"

namespace gouge {

// colour[e] for each element, elements given as `nodes_per_element` consecutive node indices.
// Throws gouge::Error if more than 64 colours would be needed.
std::vector<std::uint8_t> colour_elements(std::span<const Index> element_nodes, int nodes_per_element,
                                          Index node_count);

// Element order grouped by (colour, law), keeping the original order inside a group, and the
// batches of that order. `order[i]` is the original index of the i-th element.
struct BatchOrder {
  std::vector<Index> order;
  std::vector<ElementBatch> batches;
};
BatchOrder order_by_colour_and_law(std::span<const std::uint8_t> colour, std::span<const Index> law);

}  // namespace gouge
