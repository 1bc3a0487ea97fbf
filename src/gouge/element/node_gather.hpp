// Deterministic assembly of per-element nodal forces without colour-by-colour sweeps: each
// element writes the forces on its nodes to its own slots of a buffer (slot k of element e at
// k * element_count + e), in any order and on any number of threads; then every node adds its
// slots in a fixed order. That order is the colour order of colouring.hpp, the order in which a
// colour-by-colour scatter adds them (one element of each colour at most per node), so the sums
// are bitwise those of that scatter, whatever the thread count. Elements can then be stored and
// computed in mesh order (neighbours close in memory) instead of sweeping the mesh once per colour.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "gouge/element/node_view.hpp"
#include "gouge/mesh/mesh.hpp"

namespace gouge {

struct NodeGather {
  std::vector<Index> node;   // receiving nodes, ascending
  std::vector<Index> begin;  // slots of node[k]: slot[begin[k]] ... slot[begin[k + 1] - 1]
  std::vector<Index> slot;   // in colour order

  // The same nodes grouped by their number of slots (then ascending), for the loop of add(): one
  // loop per group with a trip count fixed at compile time, so that the branch closing a node's
  // loop is not mispredicted at every node whose slot count differs from the last one's.
  struct Group {
    Index count;  // slots per node
    Index first;  // the group's nodes are grouped_node[first] ... grouped_node[first + size - 1]
    Index size;
    Index slots;  // their slots are grouped_slot[slots] ... grouped_slot[slots + size * count - 1]
  };
  std::vector<Group> groups;
  std::vector<Index> grouped_node;
  std::vector<Index> grouped_slot;  // count slots per node, each node's in colour order

  // fx[node[k]] += bx[s] for the slots s of node[k] in order (the same for y): each node's sum is
  // the one of a loop over node/begin/slot, bit for bit. Call inside an OpenMP parallel region
  // (work-shared loops without a barrier at the end: the sums are complete at the caller's next
  // barrier, e.g. the region's end) or outside one.
  void add(const double* bx, const double* by, double* fx, double* fy) const;

  // Fills groups, grouped_node and grouped_slot from node, begin and slot.
  void group_by_count();

  // A copy whose groups list their nodes thread by thread (node_owner[v]: the thread of node v;
  // thread_split.hpp), each thread's in the order they had: inside a parallel region of `threads`
  // threads, add() then gives each thread its own nodes (grouped positions, threads = split_threads:
  // thread_offset[(threads + 1) g + t] ... [(threads + 1) g + t + 1] - 1 of group g), otherwise
  // an equal share of each group. Each node's sum is the same either way.
  NodeGather split_by_owner(std::span<const std::uint8_t> node_owner, int threads) const;
  int split_threads = 0;
  std::vector<Index> thread_offset;
};

// element_nodes: nodes_per_element node indices per element, in the kernel's element order;
// colour[e]: the element's colour (colour_elements), no two elements of one colour sharing a node.
NodeGather build_node_gather(std::span<const Index> element_nodes, int nodes_per_element,
                             std::span<const std::uint8_t> colour, Index node_count);

// The same for a kernel that stores the elements in another order: element_nodes and colour are
// in mesh order, and the kernel's element i is mesh element order[i].
NodeGather build_node_gather(std::span<const Index> element_nodes, int nodes_per_element,
                             std::span<const std::uint8_t> colour, std::span<const Index> order,
                             Index node_count);

}  // namespace gouge
