// Tests of gouge::Mesh and validate_mesh (gouge/mesh/mesh.hpp): bodies added with their sets and
// finalized into the derived lists (sub-triangles, boundary edges, resolved edge sets), and every
// kind of invalid mesh rejected with a message that names the body and the element.
#include "gouge/mesh/mesh.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "../support/errors.hpp"
#include "gouge/core/error.hpp"
#include "gouge/mesh/generators.hpp"

namespace {

using gouge::BodyKind;
using gouge::BodyMesh;
using gouge::Index;
using gouge::Mesh;
using gouge::Vec2;

using gouge::test::error_of;

// The message of finalize() on a mesh with one body "bad" (after a valid body "ok" when
// `after_valid_body`, so that indices are global).
std::string finalize_error(const BodyMesh& bad, bool after_valid_body = false) {
  Mesh m;
  if (after_valid_body) m.add_body("ok", BodyKind::block, 0, gouge::rectangle_tri3(1.0, 1.0, 1, 1));
  m.add_body("bad", BodyKind::block, 0, bad);
  const std::string e = error_of([&] { m.finalize(); });
  std::printf("  -> \"%s\"\n", e.c_str());
  return e;
}

// Four unit-square nodes and the two CCW triangles that cover the square.
BodyMesh square() {
  BodyMesh b;
  b.nodes = {{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}, {0.0, 1.0}};
  b.tri3 = {{0, 1, 2}, {0, 2, 3}};
  return b;
}

// One composite element on the corners (0,0), (1,0), (0,1) with mid-side nodes at the midpoints.
BodyMesh composite() {
  BodyMesh b;
  b.nodes = {{0.0, 0.0}, {1.0, 0.0}, {0.0, 1.0}, {0.5, 0.0}, {0.5, 0.5}, {0.0, 0.5}};
  b.tri6 = {{0, 1, 2, 3, 4, 5}};
  return b;
}

TEST(Mesh, TwoBodiesFinalizeWithSetsAndDerivedLists) {
  Mesh m;
  m.add_body("plate", BodyKind::plate, 0, gouge::rectangle_tri6(2.0, 1.0, 2, 1));
  m.add_body("grain", BodyKind::grain, 1, gouge::grain_12gon(0.4), Vec2{1.0, 2.0});
  m.finalize();
  std::printf(
      "plate (tri6 2 x 1) + grain: %u nodes (expected 15 + 19), %zu triangles (16 + 24), %zu boundary edges "
      "(12 + 12)\n",
      m.node_count(), m.triangles.size(), m.boundary_edges.size());
  EXPECT_TRUE(m.finalized());
  EXPECT_EQ(m.node_count(), 15u + 19u);
  EXPECT_EQ(m.triangles.size(), 16u + 24u);
  EXPECT_EQ(m.boundary_edges.size(), 12u + 12u);
  EXPECT_EQ(m.bodies[1].node_begin, 15u);
  EXPECT_EQ(m.bodies[1].triangle_begin, 16u);
  EXPECT_EQ(m.triangle_composite[0], 0);
  EXPECT_EQ(m.triangle_composite[7], 1);
  EXPECT_EQ(m.triangle_composite[16], -1);
  EXPECT_EQ(m.triangle_body[39], 1u);
  EXPECT_EQ(m.node_set("plate.left").size(), 3u);
  EXPECT_EQ(m.node_set("grain.all").front(), 15u);
  EXPECT_EQ(m.edge_set("grain.boundary").size(), 12u);
  EXPECT_EQ(m.body_index("grain"), 1u);
  // The grain was translated: its centre node sits at the offset.
  EXPECT_EQ(m.reference(15).x, 1.0);
  EXPECT_EQ(m.reference(15).y, 2.0);
  // Every boundary edge has the body on its left: its triangle's third vertex is to the left.
  for (const auto& e : m.boundary_edges) {
    const auto& t = m.triangles[e.triangle];
    const Index third = t[(e.local + 2) % 3];
    EXPECT_GT(gouge::signed_area(m.reference(e.a), m.reference(e.b), m.reference(third)), 0.0);
  }
  EXPECT_CONTAINS(error_of([&] { m.node_set("plate.nowhere"); }), "no node set named 'plate.nowhere'");
  EXPECT_CONTAINS(error_of([&] { m.body_index("foam"); }), "no body named 'foam'");
  EXPECT_CONTAINS(error_of([&] { m.add_body("late", BodyKind::grain, 0, gouge::grain_12gon(1.0)); }),
                  "cannot add body 'late' after finalize()");
}

TEST(Mesh, RejectsClockwiseElement) {
  BodyMesh b = square();
  b.tri3[1] = {0, 3, 2};
  const std::string e = finalize_error(b, true);
  EXPECT_CONTAINS(e, "body 'bad'");
  EXPECT_CONTAINS(e, "3-node element 3 (nodes 4, 7, 6) is clockwise");
  BodyMesh c = composite();
  c.tri6[0] = {0, 2, 1, 5, 4, 3};
  EXPECT_CONTAINS(finalize_error(c), "composite element 0 (nodes 0, 2, 1) is clockwise");
}

TEST(Mesh, RejectsDegenerateElement) {
  BodyMesh b;
  b.nodes = {{0.0, 0.0}, {1.0, 0.0}, {2.0, 0.0}};
  b.tri3 = {{0, 1, 2}};
  const std::string e = finalize_error(b);
  EXPECT_CONTAINS(e, "body 'bad': 3-node element 0 (nodes 0, 1, 2) is degenerate");
  // A composite element with valid corners whose mid-side node 3 lies on the line through the
  // mid-side nodes 4 and 5: sub-triangle (3, 4, 5) has no area.
  BodyMesh c = composite();
  c.nodes[3] = {0.25, 0.5};
  EXPECT_CONTAINS(finalize_error(c), "sub-triangle of composite element 0 (nodes 3, 4, 5) is degenerate");
}

TEST(Mesh, RejectsInvertedCompositeSubTriangle) {
  // Corners counter-clockwise, but mid-side node 4 pulled past the centre: sub-triangle (3, 4, 5)
  // turns clockwise.
  BodyMesh c = composite();
  c.nodes[4] = {0.2, 0.2};
  const std::string e = finalize_error(c);
  EXPECT_CONTAINS(e, "body 'bad': sub-triangle of composite element 0 (nodes 3, 4, 5) is clockwise");
}

TEST(Mesh, RejectsDuplicateElement) {
  BodyMesh b = square();
  b.tri3.push_back({2, 0, 1});
  EXPECT_CONTAINS(finalize_error(b), "body 'bad': duplicate 3-node elements on nodes (0, 1, 2)");
  BodyMesh c = composite();
  c.tri6.push_back(c.tri6[0]);
  EXPECT_CONTAINS(finalize_error(c), "body 'bad': duplicate composite elements");
}

TEST(Mesh, RejectsOutOfRangeIndex) {
  BodyMesh b = square();
  b.tri3[1] = {0, 2, 9};
  const std::string e = finalize_error(b, true);
  EXPECT_CONTAINS(e, "body 'bad': 3-node element 3 names node 13, outside the body's nodes [4, 8)");
  BodyMesh c = composite();
  c.tri6[0][4] = 6;
  EXPECT_CONTAINS(finalize_error(c), "composite element 0 names node 6, outside the body's nodes [0, 6)");
  BodyMesh s = square();
  s.node_sets["corner"] = {4};
  Mesh m;
  EXPECT_CONTAINS(error_of([&] { m.add_body("bad", BodyKind::block, 0, s); }),
                  "node set 'bad.corner' names node 4 of 4");
}

TEST(Mesh, RejectsRepeatedNodeInElement) {
  BodyMesh b = square();
  b.tri3[0] = {0, 1, 1};
  EXPECT_CONTAINS(finalize_error(b), "3-node element 0 repeats a node (0, 1, 1)");
  BodyMesh c = composite();
  c.tri6[0][5] = 3;
  EXPECT_CONTAINS(finalize_error(c), "composite element 0 repeats a node");
}

TEST(Mesh, RejectsUnusedNode) {
  BodyMesh b = square();
  b.nodes.push_back({5.0, 5.0});
  EXPECT_CONTAINS(finalize_error(b, true), "body 'bad': node 8 belongs to no element");
}

TEST(Mesh, RejectsDisconnectedBody) {
  BodyMesh b = square();
  b.nodes.insert(b.nodes.end(), {{3.0, 0.0}, {4.0, 0.0}, {3.0, 1.0}});
  b.tri3.push_back({4, 5, 6});
  EXPECT_CONTAINS(finalize_error(b), "body 'bad' is not connected: node 4 is not joined to node 0");
}

TEST(Mesh, RejectsNonManifoldEdgeAndBadEdgeSet) {
  BodyMesh b;
  b.nodes = {{0.0, 0.0}, {1.0, 0.0}, {0.5, 1.0}, {0.5, 2.0}, {0.3, 1.5}};
  b.tri3 = {{0, 1, 2}, {0, 1, 3}, {0, 1, 4}};
  EXPECT_CONTAINS(finalize_error(b), "edge (0, 1) is shared by 3 triangles (non-manifold mesh)");
  BodyMesh s = square();
  s.edge_sets["diagonal"] = {{0, 2}};
  EXPECT_CONTAINS(finalize_error(s),
                  "edge set 'bad.diagonal' names edge (0, 2), which is not a boundary edge");
}

TEST(Mesh, ValidateMeshCanBeCalledDirectly) {
  Mesh m;
  m.add_body("ok", BodyKind::block, 0, square());
  EXPECT_NO_THROW(gouge::validate_mesh(m));
  m.y0[2] = -1.0;  // node 2 below the x axis: triangle (0, 1, 2) turns clockwise
  const std::string e = error_of([&] { gouge::validate_mesh(m); });
  std::printf("  -> \"%s\"\n", e.c_str());
  EXPECT_CONTAINS(e, "body 'ok': 3-node element 0 (nodes 0, 1, 2) is clockwise");
  Mesh empty;
  EXPECT_CONTAINS(error_of([&] { gouge::validate_mesh(empty); }), "no bodies");
  Mesh twice;
  twice.add_body("a", BodyKind::block, 0, square());
  EXPECT_CONTAINS(error_of([&] { twice.add_body("a", BodyKind::block, 0, square()); }),
                  "two bodies are named 'a'");
}

}  // namespace
