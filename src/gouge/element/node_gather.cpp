#include "gouge/element/node_gather.hpp"

#include <algorithm>

#include "gouge/core/error.hpp"

namespace gouge {

NodeGather build_node_gather(std::span<const Index> element_nodes, int nodes_per_element,
                             std::span<const std::uint8_t> colour, Index node_count) {
  const std::size_t per = static_cast<std::size_t>(nodes_per_element);
  const std::size_t n = element_nodes.size() / per;
  std::vector<Index> count(node_count + 1, 0);
  for (Index v : element_nodes) ++count[v + 1];
  for (Index i = 0; i < node_count; ++i) count[i + 1] += count[i];
  std::vector<Index> entries(element_nodes.size());
  std::vector<Index> fill(count.begin(), count.end() - 1);
  for (std::size_t e = 0; e < n; ++e) {
    for (std::size_t k = 0; k < per; ++k) {
      entries[fill[element_nodes[e * per + k]]++] = static_cast<Index>(k * n + e);
    }
  }
  NodeGather g;
  g.slot.reserve(entries.size());
  g.begin.push_back(0);
  for (Index v = 0; v < node_count; ++v) {
    if (count[v] == count[v + 1]) continue;
    const auto first = entries.begin() + count[v], last = entries.begin() + count[v + 1];
    std::sort(first, last, [&](Index a, Index b) { return colour[a % n] < colour[b % n]; });
    for (auto it = first; it + 1 < last; ++it) {
      if (colour[*it % n] == colour[*(it + 1) % n])
        fail("node gather: node {} has two elements of one colour", v);
    }
    g.node.push_back(v);
    g.slot.insert(g.slot.end(), first, last);
    g.begin.push_back(static_cast<Index>(g.slot.size()));
  }
  return g;
}

NodeGather build_node_gather(std::span<const Index> element_nodes, int nodes_per_element,
                             std::span<const std::uint8_t> colour, std::span<const Index> order,
                             Index node_count) {
  const std::size_t per = static_cast<std::size_t>(nodes_per_element);
  std::vector<Index> nodes(order.size() * per);
  std::vector<std::uint8_t> c(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    for (std::size_t k = 0; k < per; ++k) nodes[per * i + k] = element_nodes[per * order[i] + k];
    c[i] = colour[order[i]];
  }
  return build_node_gather(nodes, nodes_per_element, c, node_count);
}

void NodeGather::add(const double* bx, const double* by, double* fx, double* fy) const {
  const Index m = static_cast<Index>(node.size());
  const Index* b = begin.data();
  const Index* s = slot.data();
  const Index* nd = node.data();
#pragma omp for schedule(static)
  for (Index k = 0; k < m; ++k) {
    const Index v = nd[k];
    double x = fx[v], y = fy[v];
    for (Index j = b[k]; j < b[k + 1]; ++j) {
      x += bx[s[j]];
      y += by[s[j]];
    }
    fx[v] = x;
    fy[v] = y;
  }
}

}  // namespace gouge
