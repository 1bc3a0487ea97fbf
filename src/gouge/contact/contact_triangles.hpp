// The contact triangles of a mesh (PHYSICS.md 4.2 item 7 and 5.2 item 1): every linear triangle
// (3-node element or composite sub-triangle, Mesh::triangles) that has at least one boundary edge
// of its body. Only these are candidates of the broad phase, and only their boundary edges carry
// target points. Structure of arrays, in ascending order of the triangle index.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "gouge/mesh/mesh.hpp"

namespace gouge {

struct ContactTriangles {
  std::vector<Index> triangle;  // index into Mesh::triangles
  std::vector<Tri3> nodes;      // counter-clockwise, as in Mesh::triangles
  std::vector<Index> body;
  // Bit k set: local edge k (from vertex k to vertex (k+1) % 3) is a boundary edge of the body.
  std::vector<std::uint8_t> boundary_mask;
  // Boundary edges of contact triangles 0..i-1 (size() + 1 entries): the boundary edges of
  // triangle i are numbered edge_begin[i], ... in the order of their local index.
  std::vector<Index> edge_begin;
  // The nodes (a, b) of those boundary edges, the body on the left of a -> b.
  std::vector<std::array<Index, 2>> edge_nodes;
  // Every node of a contact triangle, ascending (the nodes the skin check watches).
  std::vector<Index> contact_nodes;

  Index size() const { return static_cast<Index>(triangle.size()); }
  Index boundary_edge_count() const { return edge_begin.empty() ? 0 : edge_begin.back(); }
};

// Collects the contact triangles of a finalized mesh.
ContactTriangles build_contact_triangles(const Mesh& mesh);

}  // namespace gouge
