// The mesh of a whole model as structure of arrays (DESIGN.md section 3): reference node
// coordinates, 3-node triangles (CST) and 6-node composite triangles, grouped in bodies that are
// contiguous ranges of nodes and elements, with the derived lists every later stage uses
// (all linear triangles including composite sub-triangles, boundary edges per body, named node and
// edge sets). Build it with add_body() and call finalize(), which validates it.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "gouge/core/vec2.hpp"

namespace gouge {

using Index = std::uint32_t;
using Tri3 = std::array<Index, 3>;
// Composite 6-node triangle: corners 0, 1, 2 (counter-clockwise), then mid-side nodes
// 3 (on 0-1), 4 (on 1-2), 5 (on 2-0). PHYSICS.md section 3.1.
using Tri6 = std::array<Index, 6>;

// The four linear sub-triangles of a composite element, as local node indices (PHYSICS.md 3.1:
// s1 = (1,4,6), s2 = (4,2,5), s3 = (6,5,3), s4 = (4,5,6) in the 1-based numbering there).
inline constexpr std::array<std::array<int, 3>, 4> composite_sub_triangles = {
    {{0, 3, 5}, {3, 1, 4}, {5, 4, 2}, {3, 4, 5}}};

enum class BodyKind : std::uint8_t { grain, plate, foam, bar, block };
inline constexpr int body_kind_count = 5;
const char* body_kind_name(BodyKind kind);
// Parses "grain", "plate", "foam", "bar" or "block"; throws gouge::Error naming `key` otherwise.
BodyKind parse_body_kind(const std::string& name, const std::string& key);

// The mesh of one body in local numbering, as a generator returns it. Named node sets and edge
// sets (edges as ordered node pairs (a, b) with the body on the left of a->b) let constraints and
// loads refer to parts of the boundary; add_body() prefixes them with the body's name.
struct BodyMesh {
  std::vector<Vec2> nodes;
  std::vector<Tri3> tri3;
  std::vector<Tri6> tri6;
  std::map<std::string, std::vector<Index>> node_sets;
  std::map<std::string, std::vector<std::array<Index, 2>>> edge_sets;
};

struct Body {
  std::string name;
  BodyKind kind = BodyKind::block;
  Index material = 0;  // index into the model's materials
  Index node_begin = 0, node_end = 0;
  Index tri3_begin = 0, tri3_end = 0;
  Index tri6_begin = 0, tri6_end = 0;
  Index triangle_begin = 0, triangle_end = 0;  // range in Mesh::triangles (after finalize)
  Index edge_begin = 0, edge_end = 0;          // range in Mesh::boundary_edges (after finalize)
  Index node_count() const { return node_end - node_begin; }
};

// A boundary edge: used by exactly one linear triangle of its body. The body lies to the left of
// a->b, so (y_b - y_a, x_a - x_b) is the outward normal scaled by the edge length.
struct BoundaryEdge {
  Index a = 0, b = 0;
  Index triangle = 0;      // index into Mesh::triangles
  std::uint8_t local = 0;  // edge `local` of the triangle joins its vertices local and (local+1)%3
};

class Mesh {
 public:
  // Appends a body; its nodes are translated by `offset`. Returns the body index.
  Index add_body(const std::string& name, BodyKind kind, Index material, const BodyMesh& body,
                 Vec2 offset = {});
  // Builds the derived lists (triangles, boundary edges, resolved edge sets) and validates the mesh;
  // throws gouge::Error naming the body and element at the first problem found.
  void finalize();
  bool finalized() const { return finalized_; }

  Index node_count() const { return static_cast<Index>(x0.size()); }
  Index body_index(const std::string& name) const;                    // throws if unknown
  const std::vector<Index>& node_set(const std::string& name) const;  // throws if unknown
  const std::vector<Index>& edge_set(const std::string& name) const;  // indices into boundary_edges
  Vec2 reference(Index node) const { return {x0[node], y0[node]}; }

  // Reference coordinates and owning body of every node.
  std::vector<double> x0, y0;
  std::vector<Index> node_body;
  std::vector<Tri3> tri3;
  std::vector<Tri6> tri6;
  std::vector<Body> bodies;

  // Derived by finalize(): every linear triangle (the 3-node elements in order, then four
  // sub-triangles per composite element in order), its body, and -1 or its composite element.
  std::vector<Tri3> triangles;
  std::vector<Index> triangle_body;
  std::vector<std::int32_t> triangle_composite;
  std::vector<BoundaryEdge> boundary_edges;  // grouped by body (Body::edge_begin/edge_end)
  std::map<std::string, std::vector<Index>> node_sets;
  std::map<std::string, std::vector<Index>> edge_sets;

 private:
  std::map<std::string, std::vector<std::array<Index, 2>>> pending_edge_sets_;
  bool finalized_ = false;
};

// Checks a mesh given to the solver: indices in range, counter-clockwise and non-degenerate
// elements (including each composite sub-triangle), no duplicate elements, every node used, each
// body connected. Throws gouge::Error naming the body and the element. Called by finalize().
void validate_mesh(const Mesh& mesh);

// Signed area of the triangle (a, b, c): positive when counter-clockwise.
inline double signed_area(Vec2 a, Vec2 b, Vec2 c) {
  return 0.5 * cross(b - a, c - a);
}

}  // namespace gouge
