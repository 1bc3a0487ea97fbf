#include "gouge/contact/contact_triangles.hpp"

#include <algorithm>

#include "gouge/core/error.hpp"

namespace gouge {

ContactTriangles build_contact_triangles(const Mesh& mesh) {
  if (!mesh.finalized()) fail("contact: the mesh is not finalized");
  std::vector<std::uint8_t> mask(mesh.triangles.size(), 0);
  for (const BoundaryEdge& e : mesh.boundary_edges) {
    mask[e.triangle] = static_cast<std::uint8_t>(mask[e.triangle] | (1u << e.local));
  }
  ContactTriangles ct;
  ct.edge_begin.push_back(0);
  std::vector<std::uint8_t> seen(mesh.node_count(), 0);
  for (Index t = 0; t < mesh.triangles.size(); ++t) {
    if (mask[t] == 0) continue;
    ct.triangle.push_back(t);
    ct.nodes.push_back(mesh.triangles[t]);
    ct.body.push_back(mesh.triangle_body[t]);
    ct.boundary_mask.push_back(mask[t]);
    const Index edges =
        static_cast<Index>(((mask[t] >> 0) & 1u) + ((mask[t] >> 1) & 1u) + ((mask[t] >> 2) & 1u));
    ct.edge_begin.push_back(ct.edge_begin.back() + edges);
    for (int k = 0; k < 3; ++k) {
      if (mask[t] & (1u << k))
        ct.edge_nodes.push_back({mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3]});
    }
    for (Index v : mesh.triangles[t]) seen[v] = 1;
  }
  for (Index v = 0; v < mesh.node_count(); ++v) {
    if (seen[v]) ct.contact_nodes.push_back(v);
  }
  return ct;
}

}  // namespace gouge
