#include "gouge/element/colouring.hpp"

#include <algorithm>
#include <bit>
#include <numeric>

#include "gouge/core/error.hpp"

namespace gouge {

std::vector<std::uint8_t> colour_elements(std::span<const Index> element_nodes, int nodes_per_element,
                                          Index node_count) {
  const std::size_t n = element_nodes.size() / static_cast<std::size_t>(nodes_per_element);
  std::vector<std::uint64_t> used(node_count, 0);
  std::vector<std::uint8_t> colour(n);
  for (std::size_t e = 0; e < n; ++e) {
    const Index* nodes = element_nodes.data() + e * static_cast<std::size_t>(nodes_per_element);
    std::uint64_t taken = 0;
    for (int k = 0; k < nodes_per_element; ++k) taken |= used[nodes[k]];
    if (taken == ~std::uint64_t{0}) fail("element colouring: element {} needs more than 64 colours", e);
    const int c = std::countr_one(taken);
    colour[e] = static_cast<std::uint8_t>(c);
    for (int k = 0; k < nodes_per_element; ++k) used[nodes[k]] |= std::uint64_t{1} << c;
  }
  return colour;
}

BatchOrder order_by_colour_and_law(std::span<const std::uint8_t> colour, std::span<const Index> law) {
  BatchOrder out;
  out.order.resize(colour.size());
  std::iota(out.order.begin(), out.order.end(), Index{0});
  std::stable_sort(out.order.begin(), out.order.end(), [&](Index a, Index b) {
    return colour[a] != colour[b] ? colour[a] < colour[b] : law[a] < law[b];
  });
  for (std::size_t i = 0; i < out.order.size(); ++i) {
    const Index e = out.order[i];
    if (i == 0 || colour[e] != colour[out.order[i - 1]] || law[e] != law[out.order[i - 1]]) {
      out.batches.push_back({static_cast<unsigned>(i), static_cast<unsigned>(i), law[e], colour[e]});
    }
    out.batches.back().end = static_cast<unsigned>(i + 1);
  }
  return out;
}

}  // namespace gouge
