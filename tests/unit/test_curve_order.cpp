// Tests of the space-filling-curve order (gouge/mesh/curve_order.hpp): the Hilbert index against
// the curve's defining properties (a bijection of the grid whose consecutive cells share an edge,
// from (0, 0) to (2^b - 1, 0)); a shuffled mesh renumbered along the curve, which must be the same
// mesh (same elements by coordinates, same orientation, node and edge sets naming the same points
// in the same order) with its elements' nodes nearer in memory than in the row-by-row numbering;
// and the fault-gouge model with its plates in either numbering, which must be the same mesh.
#include "gouge/mesh/curve_order.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <numeric>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "../support/errors.hpp"
#include "gouge/core/rng.hpp"
#include "gouge/mesh/generators.hpp"
#include "gouge/scenario/fault_gouge.hpp"

namespace {

using gouge::BodyMesh;
using gouge::Index;
using gouge::Tri3;
using gouge::Vec2;

TEST(CurveOrder, HilbertIndexVisitsEveryCellOnceThroughNeighbours) {
  for (int bits : {1, 2, 3, 5}) {
    const std::uint32_t n = 1u << bits;
    std::vector<std::array<std::uint32_t, 2>> cell_at(std::size_t{n} * n, {n, n});
    for (std::uint32_t x = 0; x < n; ++x) {
      for (std::uint32_t y = 0; y < n; ++y) {
        const std::uint64_t d = gouge::hilbert_index(x, y, bits);
        ASSERT_LT(d, std::uint64_t{n} * n) << "bits " << bits;
        ASSERT_EQ(cell_at[d][0], n) << "bits " << bits << ": two cells at " << d;
        cell_at[d] = {x, y};
      }
    }
    EXPECT_EQ(cell_at.front()[0], 0u);
    EXPECT_EQ(cell_at.front()[1], 0u);
    EXPECT_EQ(cell_at.back()[0], n - 1);
    EXPECT_EQ(cell_at.back()[1], 0u);
    for (std::size_t d = 1; d < cell_at.size(); ++d) {
      const int dx = std::abs(int(cell_at[d][0]) - int(cell_at[d - 1][0]));
      const int dy = std::abs(int(cell_at[d][1]) - int(cell_at[d - 1][1]));
      ASSERT_EQ(dx + dy, 1) << "bits " << bits << ": cells " << d - 1 << " and " << d
                            << " are not neighbours";
    }
  }
}

TEST(CurveOrder, HilbertIndexRejectsBadArguments) {
  EXPECT_CONTAINS(gouge::test::error_of([] { gouge::hilbert_index(0, 0, 0); }), "bits = 0");
  EXPECT_CONTAINS(gouge::test::error_of([] { gouge::hilbert_index(4, 0, 2); }), "outside");
}

TEST(CurveOrder, PointsInOneCellKeepTheirOrder) {
  const std::vector<Vec2> points = {{1.0, 1.0}, {0.0, 0.0}, {1.0, 1.0}, {0.0, 0.0}, {1.0, 0.0}};
  const std::vector<Index> order = gouge::hilbert_order(points);
  // (0,0) first, (1,1) before (1,0) on a curve that ends at (max, 0); equal points in input order.
  EXPECT_EQ(order, (std::vector<Index>{1, 3, 0, 2, 4}));
}

// Nodes of each element as coordinates, corners rotated so the smallest comes first (the element is
// the same whatever corner a numbering starts at, but must keep its orientation).
std::multiset<std::vector<double>> element_coordinates(const BodyMesh& m) {
  std::multiset<std::vector<double>> out;
  for (const Tri3& t : m.tri3) {
    std::array<Vec2, 3> p = {m.nodes[t[0]], m.nodes[t[1]], m.nodes[t[2]]};
    const auto first = std::min_element(
        p.begin(), p.end(), [](Vec2 a, Vec2 b) { return std::tie(a.x, a.y) < std::tie(b.x, b.y); });
    std::rotate(p.begin(), first, p.end());
    out.insert({p[0].x, p[0].y, p[1].x, p[1].y, p[2].x, p[2].y});
  }
  return out;
}

// Median over the elements of (largest - smallest node number): how far apart in memory an
// element's nodes are.
double median_span(const BodyMesh& m) {
  std::vector<Index> span;
  for (const Tri3& t : m.tri3)
    span.push_back(*std::max_element(t.begin(), t.end()) - *std::min_element(t.begin(), t.end()));
  std::nth_element(span.begin(), span.begin() + span.size() / 2, span.end());
  return span[span.size() / 2];
}

// The mesh with its nodes and elements in a random order (node sets and edge sets follow).
BodyMesh shuffled(const BodyMesh& m, std::uint64_t seed) {
  gouge::Rng rng(seed);
  std::vector<Index> perm(m.nodes.size());
  std::iota(perm.begin(), perm.end(), Index{0});
  for (std::size_t i = perm.size() - 1; i > 0; --i) std::swap(perm[i], perm[rng.below(i + 1)]);
  BodyMesh s = m;
  for (std::size_t v = 0; v < perm.size(); ++v) s.nodes[perm[v]] = m.nodes[v];
  for (Tri3& t : s.tri3) {
    for (Index& v : t) v = perm[v];
  }
  for (std::size_t i = s.tri3.size() - 1; i > 0; --i) std::swap(s.tri3[i], s.tri3[rng.below(i + 1)]);
  for (auto& [name, set] : s.node_sets) {
    for (Index& v : set) v = perm[v];
  }
  for (auto& [name, set] : s.edge_sets) {
    for (auto& e : set) e = {perm[e[0]], perm[e[1]]};
  }
  return s;
}

TEST(CurveOrder, RenumberedMeshIsTheSameMeshWithNearerNodes) {
  const int nx = 32, ny = 32;
  const BodyMesh rows = gouge::rectangle_tri3(1.0, 1.0, nx, ny);
  BodyMesh m = shuffled(rows, 7);
  // A list whose order means something, like a plate's sensors.
  m.node_sets["listed"] = {m.tri3[5][0], m.tri3[900][1], m.tri3[17][2]};
  const BodyMesh before = m;
  gouge::order_along_curve(m);

  ASSERT_EQ(m.nodes.size(), before.nodes.size());
  ASSERT_EQ(m.tri3.size(), before.tri3.size());
  EXPECT_EQ(element_coordinates(m), element_coordinates(before));
  for (const Tri3& t : m.tri3)
    EXPECT_GT(gouge::signed_area(m.nodes[t[0]], m.nodes[t[1]], m.nodes[t[2]]), 0.0);
  ASSERT_EQ(m.node_sets.size(), before.node_sets.size());
  for (const auto& [name, set] : before.node_sets) {
    const auto& now = m.node_sets.at(name);
    ASSERT_EQ(now.size(), set.size()) << name;
    for (std::size_t k = 0; k < set.size(); ++k) {
      EXPECT_EQ(m.nodes[now[k]].x, before.nodes[set[k]].x) << name << " " << k;
      EXPECT_EQ(m.nodes[now[k]].y, before.nodes[set[k]].y) << name << " " << k;
    }
  }
  for (const auto& [name, set] : before.edge_sets) {
    const auto& now = m.edge_sets.at(name);
    ASSERT_EQ(now.size(), set.size()) << name;
    for (std::size_t k = 0; k < set.size(); ++k) {
      for (int q = 0; q < 2; ++q) {
        EXPECT_EQ(m.nodes[now[k][q]].x, before.nodes[set[k][q]].x) << name << " " << k;
        EXPECT_EQ(m.nodes[now[k][q]].y, before.nodes[set[k][q]].y) << name << " " << k;
      }
    }
  }

  // Row by row, an element's nodes lie a row (nx + 1 nodes) apart or one more; shuffled, about a third
  // of the mesh. Along the curve most elements' nodes are numbered together.
  const double row_span = median_span(rows), shuffled_span = median_span(before), curve_span = median_span(m);
  EXPECT_GE(row_span, nx + 1);
  EXPECT_LE(row_span, nx + 2);
  EXPECT_GT(shuffled_span, 0.2 * static_cast<double>(m.nodes.size()));
  EXPECT_LT(curve_span, 0.25 * row_span) << "row " << row_span << ", curve " << curve_span;

  // Elements consecutive in the new order are neighbours: mean centroid step about one cell.
  double step = 0.0;
  for (std::size_t e = 1; e < m.tri3.size(); ++e) {
    auto centroid = [&](const Tri3& t) {
      return (1.0 / 3.0) * (m.nodes[t[0]] + m.nodes[t[1]] + m.nodes[t[2]]);
    };
    step += gouge::norm(centroid(m.tri3[e]) - centroid(m.tri3[e - 1]));
  }
  step /= static_cast<double>(m.tri3.size() - 1);
  EXPECT_LT(step, 2.0 / nx);
}

// A small fault-gouge model: 3 x 8 grains between 60 x 20 mm plates.
gouge::FaultGougeGeometry small_fault() {
  gouge::FaultGougeGeometry g;
  g.rows = 3;
  g.columns = 8;
  g.plate_width = 0.06;
  g.plate_height = 0.02;
  g.foam_width = 10e-3;
  g.sensors_per_row = 5;
  g.far_element = 4e-3;
  g.refine_distance = 5e-3;
  return g;
}

TEST(CurveOrder, FaultGougePlatesAreTheSameMeshInEitherNumbering) {
  gouge::FaultGougeGeometry g = small_fault();
  const gouge::FaultGougeMaterials mats = gouge::FaultGougeMaterials::paper();
  g.plate_order = gouge::FaultGougeGeometry::PlateOrder::gmsh;
  gouge::FaultGougeModel gmsh = gouge::build_fault_gouge(g, mats);
  g.plate_order = gouge::FaultGougeGeometry::PlateOrder::curve;
  gouge::FaultGougeModel curve = gouge::build_fault_gouge(g, mats);
  gmsh.model.mesh.finalize();  // the boundary edges
  curve.model.mesh.finalize();
  const gouge::Mesh &a = gmsh.model.mesh, &b = curve.model.mesh;

  ASSERT_EQ(a.bodies.size(), b.bodies.size());
  ASSERT_EQ(a.node_count(), b.node_count());
  ASSERT_EQ(a.tri3.size(), b.tri3.size());
  ASSERT_EQ(a.tri6.size(), b.tri6.size());
  for (Index k = 0; k < a.bodies.size(); ++k) {
    const gouge::Body &ba = a.bodies[k], &bb = b.bodies[k];
    EXPECT_EQ(ba.name, bb.name);
    EXPECT_EQ(ba.node_begin, bb.node_begin);
    EXPECT_EQ(ba.node_end, bb.node_end);
    EXPECT_EQ(ba.tri6_begin, bb.tri6_begin);
    EXPECT_EQ(ba.tri6_end, bb.tri6_end);
  }
  // Bodies other than the plates: node for node the same.
  std::size_t plate_nodes_moved = 0;
  for (Index v = 0; v < a.node_count(); ++v) {
    const gouge::BodyKind kind = a.bodies[a.node_body[v]].kind;
    if (kind != gouge::BodyKind::plate) {
      EXPECT_EQ(a.x0[v], b.x0[v]) << "node " << v;
      EXPECT_EQ(a.y0[v], b.y0[v]) << "node " << v;
    } else if (a.x0[v] != b.x0[v] || a.y0[v] != b.y0[v]) {
      ++plate_nodes_moved;
    }
  }
  EXPECT_EQ(a.tri3, b.tri3);
  EXPECT_GT(plate_nodes_moved, 0u);
  // Each plate: the same nodes (as points) and the same elements (by their nodes' coordinates, in
  // their local order, so with the same orientation and mid-side nodes).
  for (Index plate : {curve.bottom_plate, curve.top_plate}) {
    const gouge::Body& body = b.bodies[plate];
    auto points = [&](const gouge::Mesh& m) {
      std::multiset<std::pair<double, double>> s;
      for (Index v = body.node_begin; v < body.node_end; ++v) s.insert({m.x0[v], m.y0[v]});
      return s;
    };
    auto elements = [&](const gouge::Mesh& m) {
      std::multiset<std::vector<double>> s;
      for (Index e = body.tri6_begin; e < body.tri6_end; ++e) {
        std::vector<double> c;
        for (Index v : m.tri6[e]) c.insert(c.end(), {m.x0[v], m.y0[v]});
        s.insert(c);
      }
      return s;
    };
    EXPECT_EQ(points(a), points(b)) << body.name;
    EXPECT_EQ(elements(a), elements(b)) << body.name;
  }
  // Sensors: the same points, in the same (x) order.
  ASSERT_EQ(gmsh.sensors_bottom.size(), curve.sensors_bottom.size());
  ASSERT_EQ(gmsh.sensors_top.size(), curve.sensors_top.size());
  for (std::size_t k = 0; k < gmsh.sensors_bottom.size(); ++k) {
    EXPECT_EQ(a.x0[gmsh.sensors_bottom[k]], b.x0[curve.sensors_bottom[k]]);
    EXPECT_EQ(a.y0[gmsh.sensors_bottom[k]], b.y0[curve.sensors_bottom[k]]);
    EXPECT_EQ(a.x0[gmsh.sensors_top[k]], b.x0[curve.sensors_top[k]]);
    EXPECT_EQ(a.y0[gmsh.sensors_top[k]], b.y0[curve.sensors_top[k]]);
  }
  // The rigid groups (bar and plate face) hold the same points.
  ASSERT_EQ(gmsh.model.rigid_groups.size(), curve.model.rigid_groups.size());
  for (std::size_t q = 0; q < gmsh.model.rigid_groups.size(); ++q) {
    std::multiset<std::pair<double, double>> pa, pb;
    for (Index v : gmsh.model.rigid_groups[q].nodes) pa.insert({a.x0[v], a.y0[v]});
    for (Index v : curve.model.rigid_groups[q].nodes) pb.insert({b.x0[v], b.y0[v]});
    EXPECT_EQ(pa, pb) << gmsh.model.rigid_groups[q].name;
  }
  // The boundary edges the contact and the loads use: the same segments.
  auto edges = [](const gouge::Mesh& m) {
    std::multiset<std::vector<double>> s;
    for (const gouge::BoundaryEdge& e : m.boundary_edges)
      s.insert({m.x0[e.a], m.y0[e.a], m.x0[e.b], m.y0[e.b]});
    return s;
  };
  EXPECT_GT(a.boundary_edges.size(), 0u);
  EXPECT_EQ(edges(a), edges(b));
}

}  // namespace

namespace {

// Node order "columns" against "rows": the same bodies (by name: the same grain at the same place
// with the same mesh), the grains column by column, each plate the same mesh along its curve
// backwards, so that its first nodes are in its right half and its last ones in its left half.
TEST(CurveOrder, FaultGougeColumnsAreTheSameModelInAnotherOrder) {
  gouge::FaultGougeGeometry g = small_fault();
  const gouge::FaultGougeMaterials mats = gouge::FaultGougeMaterials::paper();
  gouge::FaultGougeModel rows = gouge::build_fault_gouge(g, mats);
  g.node_order = gouge::FaultGougeGeometry::NodeOrder::columns;
  gouge::FaultGougeModel columns = gouge::build_fault_gouge(g, mats);
  const gouge::Mesh &a = rows.model.mesh, &b = columns.model.mesh;
  ASSERT_EQ(a.bodies.size(), b.bodies.size());
  ASSERT_EQ(a.node_count(), b.node_count());
  // Every body by name: the same nodes as points, in the same order for all but the plates.
  std::map<std::string, Index> in_b;
  for (Index k = 0; k < b.bodies.size(); ++k) in_b[b.bodies[k].name] = k;
  for (const gouge::Body& ba : a.bodies) {
    ASSERT_TRUE(in_b.count(ba.name)) << ba.name;
    const gouge::Body& bb = b.bodies[in_b[ba.name]];
    ASSERT_EQ(ba.node_end - ba.node_begin, bb.node_end - bb.node_begin) << ba.name;
    std::multiset<std::pair<double, double>> pa, pb;
    for (Index v = 0; v < ba.node_end - ba.node_begin; ++v) {
      pa.insert({a.x0[ba.node_begin + v], a.y0[ba.node_begin + v]});
      pb.insert({b.x0[bb.node_begin + v], b.y0[bb.node_begin + v]});
      if (ba.kind != gouge::BodyKind::plate) {
        EXPECT_EQ(a.x0[ba.node_begin + v], b.x0[bb.node_begin + v]) << ba.name;
        EXPECT_EQ(a.y0[ba.node_begin + v], b.y0[bb.node_begin + v]) << ba.name;
      }
    }
    EXPECT_EQ(pa, pb) << ba.name;
  }
  // The grains column by column: grain_{row * columns + column} at body first_grain + column * rows + row.
  for (int i = 0; i < g.columns; ++i) {
    for (int j = 0; j < g.rows; ++j) {
      const Index body = columns.first_grain + static_cast<Index>(i * g.rows + j);
      EXPECT_EQ(b.bodies[body].name, "grain_" + std::to_string(j * g.columns + i));
    }
  }
  // Each plate backwards along its curve: its first nodes right of its middle, its last left.
  for (Index plate : {columns.bottom_plate, columns.top_plate}) {
    const gouge::Body& body = b.bodies[plate];
    const Index n = body.node_end - body.node_begin, tenth = n / 10;
    double first = 0.0, last = 0.0;
    for (Index v = 0; v < tenth; ++v) {
      first += b.x0[body.node_begin + v];
      last += b.x0[body.node_end - 1 - v];
    }
    EXPECT_GT(first / tenth, 0.5 * g.plate_width) << body.name;
    EXPECT_LT(last / tenth, 0.5 * g.plate_width) << body.name;
  }
}

}  // namespace
