#include "gouge/mesh/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <tuple>

#include "gouge/core/error.hpp"

namespace gouge {

const char* body_kind_name(BodyKind kind) {
  switch (kind) {
    case BodyKind::grain:
      return "grain";
    case BodyKind::plate:
      return "plate";
    case BodyKind::foam:
      return "foam";
    case BodyKind::bar:
      return "bar";
    case BodyKind::block:
      return "block";
  }
  return "?";
}

BodyKind parse_body_kind(const std::string& name, const std::string& key) {
  for (int k = 0; k < body_kind_count; ++k) {
    const auto kind = static_cast<BodyKind>(k);
    if (name == body_kind_name(kind)) return kind;
  }
  fail("{} = '{}': not a body kind (allowed: grain, plate, foam, bar, block)", key, name);
}

Index Mesh::add_body(const std::string& name, BodyKind kind, Index material, const BodyMesh& body,
                     Vec2 offset) {
  if (finalized_) fail("mesh: cannot add body '{}' after finalize()", name);
  for (const auto& b : bodies) {
    if (b.name == name) fail("mesh: two bodies are named '{}'", name);
  }
  Body b;
  b.name = name;
  b.kind = kind;
  b.material = material;
  const Index base = node_count();
  b.node_begin = base;
  for (const Vec2& p : body.nodes) {
    x0.push_back(p.x + offset.x);
    y0.push_back(p.y + offset.y);
    node_body.push_back(static_cast<Index>(bodies.size()));
  }
  b.node_end = node_count();
  b.tri3_begin = static_cast<Index>(tri3.size());
  for (const Tri3& t : body.tri3) tri3.push_back({t[0] + base, t[1] + base, t[2] + base});
  b.tri3_end = static_cast<Index>(tri3.size());
  b.tri6_begin = static_cast<Index>(tri6.size());
  for (const Tri6& t : body.tri6) {
    Tri6 s;
    for (int i = 0; i < 6; ++i) s[i] = t[i] + base;
    tri6.push_back(s);
  }
  b.tri6_end = static_cast<Index>(tri6.size());
  for (const auto& [set, nodes] : body.node_sets) {
    auto& out = node_sets[name + "." + set];
    for (Index n : nodes) {
      if (n >= body.nodes.size())
        fail("mesh: node set '{}.{}' names node {} of {}", name, set, n, body.nodes.size());
      out.push_back(n + base);
    }
  }
  for (const auto& [set, edges] : body.edge_sets) {
    auto& out = pending_edge_sets_[name + "." + set];
    for (const auto& e : edges) out.push_back({e[0] + base, e[1] + base});
  }
  bodies.push_back(b);
  return static_cast<Index>(bodies.size() - 1);
}

Index Mesh::body_index(const std::string& name) const {
  for (Index i = 0; i < bodies.size(); ++i) {
    if (bodies[i].name == name) return i;
  }
  fail("mesh: no body named '{}'", name);
}

const std::vector<Index>& Mesh::node_set(const std::string& name) const {
  const auto it = node_sets.find(name);
  if (it == node_sets.end()) fail("mesh: no node set named '{}'", name);
  return it->second;
}

const std::vector<Index>& Mesh::edge_set(const std::string& name) const {
  const auto it = edge_sets.find(name);
  if (it == edge_sets.end()) fail("mesh: no edge set named '{}'", name);
  return it->second;
}

void Mesh::finalize() {
  if (finalized_) return;
  validate_mesh(*this);

  // All linear triangles: 3-node elements first, then the composite sub-triangles. Kept in body
  // order: bodies are contiguous in tri3 and in tri6, so build per body.
  triangles.clear();
  triangle_body.clear();
  triangle_composite.clear();
  for (Index bi = 0; bi < bodies.size(); ++bi) {
    Body& b = bodies[bi];
    b.triangle_begin = static_cast<Index>(triangles.size());
    for (Index e = b.tri3_begin; e < b.tri3_end; ++e) {
      triangles.push_back(tri3[e]);
      triangle_body.push_back(bi);
      triangle_composite.push_back(-1);
    }
    for (Index e = b.tri6_begin; e < b.tri6_end; ++e) {
      for (const auto& s : composite_sub_triangles) {
        triangles.push_back({tri6[e][s[0]], tri6[e][s[1]], tri6[e][s[2]]});
        triangle_body.push_back(bi);
        triangle_composite.push_back(static_cast<std::int32_t>(e));
      }
    }
    b.triangle_end = static_cast<Index>(triangles.size());
  }

  // Boundary edges: edges used by exactly one triangle of the body.
  boundary_edges.clear();
  struct EdgeUse {
    Index lo, hi, triangle;
    std::uint8_t local;
  };
  std::vector<EdgeUse> uses;
  for (Body& b : bodies) {
    uses.clear();
    for (Index t = b.triangle_begin; t < b.triangle_end; ++t) {
      for (std::uint8_t k = 0; k < 3; ++k) {
        const Index a = triangles[t][k], c = triangles[t][(k + 1) % 3];
        uses.push_back({std::min(a, c), std::max(a, c), t, k});
      }
    }
    std::sort(uses.begin(), uses.end(), [](const EdgeUse& p, const EdgeUse& q) {
      return std::tie(p.lo, p.hi, p.triangle) < std::tie(q.lo, q.hi, q.triangle);
    });
    b.edge_begin = static_cast<Index>(boundary_edges.size());
    for (std::size_t i = 0; i < uses.size();) {
      std::size_t j = i + 1;
      while (j < uses.size() && uses[j].lo == uses[i].lo && uses[j].hi == uses[i].hi) ++j;
      if (j - i > 2) {
        fail("mesh: body '{}': edge ({}, {}) is shared by {} triangles (non-manifold mesh)", b.name,
             uses[i].lo, uses[i].hi, j - i);
      }
      if (j - i == 1) {
        const EdgeUse& u = uses[i];
        const Tri3& t = triangles[u.triangle];
        boundary_edges.push_back({t[u.local], t[(u.local + 1) % 3], u.triangle, u.local});
      }
      i = j;
    }
    b.edge_end = static_cast<Index>(boundary_edges.size());
  }

  // Resolve the generators' edge sets to boundary-edge indices.
  edge_sets.clear();
  for (const auto& [name, edges] : pending_edge_sets_) {
    auto& out = edge_sets[name];
    for (const auto& e : edges) {
      const Index body = node_body[e[0]];
      const Body& b = bodies[body];
      Index found = static_cast<Index>(boundary_edges.size());
      for (Index i = b.edge_begin; i < b.edge_end; ++i) {
        const BoundaryEdge& be = boundary_edges[i];
        if ((be.a == e[0] && be.b == e[1]) || (be.a == e[1] && be.b == e[0])) {
          found = i;
          break;
        }
      }
      if (found == boundary_edges.size()) {
        fail("mesh: edge set '{}' names edge ({}, {}), which is not a boundary edge", name, e[0], e[1]);
      }
      out.push_back(found);
    }
  }
  pending_edge_sets_.clear();
  finalized_ = true;
}

namespace {

Index find_root(std::vector<Index>& parent, Index i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

void check_triangle(const Mesh& m, const Body& b, const char* what, Index element, Index a, Index bb,
                    Index c) {
  const Vec2 pa = m.reference(a), pb = m.reference(bb), pc = m.reference(c);
  const double area = signed_area(pa, pb, pc);
  const double longest = std::max({dot(pb - pa, pb - pa), dot(pc - pb, pc - pb), dot(pa - pc, pa - pc)});
  if (!(std::isfinite(area) && std::isfinite(longest))) {
    fail("mesh: body '{}': {} {} has non-finite node coordinates", b.name, what, element);
  }
  if (std::abs(area) <= 1e-10 * longest) {
    fail("mesh: body '{}': {} {} (nodes {}, {}, {}) is degenerate (area {:.3e} m^2)", b.name, what, element,
         a, bb, c, area);
  }
  if (area < 0.0) {
    fail(
        "mesh: body '{}': {} {} (nodes {}, {}, {}) is clockwise (signed area {:.3e} m^2); elements "
        "must be counter-clockwise",
        b.name, what, element, a, bb, c, area);
  }
}

}  // namespace

void validate_mesh(const Mesh& m) {
  const Index n = m.node_count();
  if (m.y0.size() != n || m.node_body.size() != n) fail("mesh: node arrays have different lengths");
  if (m.bodies.empty()) fail("mesh: no bodies");
  std::vector<char> used(n, 0);
  std::vector<Index> parent(n);
  std::iota(parent.begin(), parent.end(), Index{0});
  auto join = [&](Index p, Index q) { parent[find_root(parent, p)] = find_root(parent, q); };

  for (const Body& b : m.bodies) {
    if (b.node_begin >= b.node_end) fail("mesh: body '{}' has no nodes", b.name);
    if (b.tri3_begin == b.tri3_end && b.tri6_begin == b.tri6_end)
      fail("mesh: body '{}' has no elements", b.name);
    auto in_body = [&](Index node) { return node >= b.node_begin && node < b.node_end; };

    std::vector<std::array<Index, 3>> keys3;
    for (Index e = b.tri3_begin; e < b.tri3_end; ++e) {
      const Tri3& t = m.tri3[e];
      for (Index v : t) {
        if (!in_body(v)) {
          fail("mesh: body '{}': 3-node element {} names node {}, outside the body's nodes [{}, {})", b.name,
               e, v, b.node_begin, b.node_end);
        }
      }
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
        fail("mesh: body '{}': 3-node element {} repeats a node ({}, {}, {})", b.name, e, t[0], t[1], t[2]);
      }
      check_triangle(m, b, "3-node element", e, t[0], t[1], t[2]);
      std::array<Index, 3> k = t;
      std::sort(k.begin(), k.end());
      keys3.push_back(k);
      for (Index v : t) used[v] = 1;
      join(t[0], t[1]);
      join(t[0], t[2]);
    }
    std::vector<std::array<Index, 6>> keys6;
    for (Index e = b.tri6_begin; e < b.tri6_end; ++e) {
      const Tri6& t = m.tri6[e];
      for (Index v : t) {
        if (!in_body(v)) {
          fail("mesh: body '{}': composite element {} names node {}, outside the body's nodes [{}, {})",
               b.name, e, v, b.node_begin, b.node_end);
        }
      }
      std::array<Index, 6> k = t;
      std::sort(k.begin(), k.end());
      if (std::adjacent_find(k.begin(), k.end()) != k.end()) {
        fail("mesh: body '{}': composite element {} repeats a node", b.name, e);
      }
      check_triangle(m, b, "composite element", e, t[0], t[1], t[2]);
      for (const auto& s : composite_sub_triangles) {
        check_triangle(m, b, "sub-triangle of composite element", e, t[s[0]], t[s[1]], t[s[2]]);
      }
      keys6.push_back(k);
      for (Index v : t) {
        used[v] = 1;
        join(t[0], v);
      }
    }
    std::sort(keys3.begin(), keys3.end());
    if (auto it = std::adjacent_find(keys3.begin(), keys3.end()); it != keys3.end()) {
      fail("mesh: body '{}': duplicate 3-node elements on nodes ({}, {}, {})", b.name, (*it)[0], (*it)[1],
           (*it)[2]);
    }
    std::sort(keys6.begin(), keys6.end());
    if (auto it = std::adjacent_find(keys6.begin(), keys6.end()); it != keys6.end()) {
      fail("mesh: body '{}': duplicate composite elements on corner nodes including {}", b.name, (*it)[0]);
    }
    for (Index v = b.node_begin; v < b.node_end; ++v) {
      if (!used[v]) fail("mesh: body '{}': node {} belongs to no element", b.name, v);
    }
    const Index root = find_root(parent, b.node_begin);
    for (Index v = b.node_begin; v < b.node_end; ++v) {
      if (find_root(parent, v) != root) {
        fail("mesh: body '{}' is not connected: node {} is not joined to node {} through elements", b.name, v,
             b.node_begin);
      }
    }
  }
  // Bodies must tile the node and element arrays contiguously, in order.
  Index node = 0, e3 = 0, e6 = 0;
  for (const Body& b : m.bodies) {
    if (b.node_begin != node || b.tri3_begin != e3 || b.tri6_begin != e6) {
      fail("mesh: body '{}' does not follow the previous body contiguously", b.name);
    }
    node = b.node_end;
    e3 = b.tri3_end;
    e6 = b.tri6_end;
  }
  if (node != n || e3 != m.tri3.size() || e6 != m.tri6.size()) {
    fail("mesh: nodes or elements beyond the last body");
  }
}

}  // namespace gouge
