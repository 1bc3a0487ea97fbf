#include "gouge/element/node_gather.hpp"

#include <omp.h>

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
  g.group_by_count();
  return g;
}

void NodeGather::group_by_count() {
  const std::size_t m = node.size();
  std::vector<Index> order(m);
  for (std::size_t k = 0; k < m; ++k) order[k] = static_cast<Index>(k);
  auto count = [&](Index k) { return begin[k + 1] - begin[k]; };
  std::stable_sort(order.begin(), order.end(), [&](Index a, Index b) { return count(a) < count(b); });
  groups.clear();
  grouped_node.clear();
  grouped_slot.clear();
  grouped_node.reserve(m);
  grouped_slot.reserve(slot.size());
  for (std::size_t q = 0; q < m; ++q) {
    const Index k = order[q];
    const Index c = count(k);
    if (groups.empty() || groups.back().count != c) {
      groups.push_back({c, static_cast<Index>(q), 0, static_cast<Index>(grouped_slot.size())});
    }
    ++groups.back().size;
    grouped_node.push_back(node[k]);
    grouped_slot.insert(grouped_slot.end(), slot.begin() + begin[k], slot.begin() + begin[k + 1]);
  }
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

NodeGather NodeGather::split_by_owner(std::span<const std::uint8_t> node_owner, int threads) const {
  if (threads < 1 || threads > 255) fail("node gather: {} threads (1 to 255 allowed)", threads);
  NodeGather g = *this;
  g.split_threads = threads;
  const std::size_t nt = static_cast<std::size_t>(threads);
  g.thread_offset.assign(groups.size() * (nt + 1), 0);
  for (std::size_t q = 0; q < groups.size(); ++q) {
    const Group& grp = groups[q];
    const std::size_t c = grp.count;
    Index* out_node = g.grouped_node.data() + grp.first;
    Index* out_slot = g.grouped_slot.data() + grp.slots;
    Index* offset = g.thread_offset.data() + q * (nt + 1);
    Index k = 0;
    for (std::size_t t = 0; t < nt; ++t) {
      offset[t] = k;
      for (Index j = 0; j < grp.size; ++j) {
        const Index v = grouped_node[grp.first + j];
        if (node_owner[v] != t) continue;
        out_node[k] = v;
        std::copy_n(grouped_slot.begin() + grp.slots + c * j, c, out_slot + c * k);
        ++k;
      }
    }
    offset[nt] = k;
    if (k != grp.size)
      fail("node gather: {} of the {} nodes of a group have a thread below {}", k, grp.size, threads);
  }
  return g;
}

namespace {

// The nodes nd[lo .. hi-1] with c slots each (s[c k] ... s[c k + c - 1] for node k); c is C when
// C > 0 (a trip count fixed at compile time), else `count`.
template <int C>
void add_group(Index count, const Index* nd, const Index* s, Index lo, Index hi, const double* bx,
               const double* by, double* fx, double* fy) {
  const Index c = C > 0 ? static_cast<Index>(C) : count;
  for (Index k = lo; k < hi; ++k) {
    const Index v = nd[k];
    const Index* sk = s + static_cast<std::size_t>(c) * k;
    double x = fx[v], y = fy[v];
    for (Index j = 0; j < c; ++j) {
      x += bx[sk[j]];
      y += by[sk[j]];
    }
    fx[v] = x;
    fy[v] = y;
  }
}

}  // namespace

void NodeGather::add(const double* bx, const double* by, double* fx, double* fy) const {
  // Each node is written once, by one thread: the groups' loops need no barrier between them.
  const std::size_t team = static_cast<std::size_t>(omp_get_num_threads());
  const std::size_t me = static_cast<std::size_t>(omp_get_thread_num());
  const bool split = split_threads > 1 && team == static_cast<std::size_t>(split_threads);
  for (std::size_t q = 0; q < groups.size(); ++q) {
    const Group& g = groups[q];
    const Index* nd = grouped_node.data() + g.first;
    const Index* s = grouped_slot.data() + g.slots;
    const Index c = g.count;
    Index lo, hi;
    if (split) {
      lo = thread_offset[q * (team + 1) + me];
      hi = thread_offset[q * (team + 1) + me + 1];
    } else {
      lo = static_cast<Index>(g.size * me / team);
      hi = static_cast<Index>(g.size * (me + 1) / team);
    }
    switch (c) {
      case 1:
        add_group<1>(c, nd, s, lo, hi, bx, by, fx, fy);
        break;
      case 2:
        add_group<2>(c, nd, s, lo, hi, bx, by, fx, fy);
        break;
      case 3:
        add_group<3>(c, nd, s, lo, hi, bx, by, fx, fy);
        break;
      case 4:
        add_group<4>(c, nd, s, lo, hi, bx, by, fx, fy);
        break;
      case 5:
        add_group<5>(c, nd, s, lo, hi, bx, by, fx, fy);
        break;
      case 6:
        add_group<6>(c, nd, s, lo, hi, bx, by, fx, fy);
        break;
      case 7:
        add_group<7>(c, nd, s, lo, hi, bx, by, fx, fy);
        break;
      case 8:
        add_group<8>(c, nd, s, lo, hi, bx, by, fx, fy);
        break;
      default:
        add_group<0>(c, nd, s, lo, hi, bx, by, fx, fy);
        break;
    }
  }
}

}  // namespace gouge
