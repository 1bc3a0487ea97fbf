// Tests of the Gmsh polygon mesher (gouge/mesh/gmsh_polygon.hpp): composite meshes of regions
// bounded by lines and circular arcs, checked for validity (Mesh::finalize), the node-count
// identity of a simply connected composite mesh, area against the analytic area of the region
// (exactly, once the circular segments cut off by the boundary chords are added back), nodes of
// arc segments on their circles, edge sets that sum to the side lengths, size fields, the
// full-size plate with 200 half-disk teeth of the fault model (time and element count printed),
// determinism and thread safety, and the error messages of invalid input.
#include "gouge/mesh/gmsh_polygon.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <clocale>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "../support/errors.hpp"
#include "gouge/core/error.hpp"

namespace {

using gouge::ArcPolygon;
using gouge::BodyKind;
using gouge::BodyMesh;
using gouge::GmshMeshOptions;
using gouge::Index;
using gouge::Mesh;
using gouge::Vec2;
using Segment = gouge::ArcPolygon::Segment;

constexpr double pi = std::numbers::pi;

using gouge::test::error_of;

Mesh finalized(const BodyMesh& body) {
  Mesh m;
  m.add_body("p", BodyKind::plate, 0, body);
  m.finalize();
  return m;
}

double total_area(const Mesh& m) {
  double a = 0.0;
  for (const auto& t : m.triangles)
    a += gouge::signed_area(m.reference(t[0]), m.reference(t[1]), m.reference(t[2]));
  return a;
}

double edge_set_length(const Mesh& m, const std::string& tag) {
  double length = 0.0;
  for (Index i : m.edge_set("p." + tag)) {
    length += gouge::norm(m.reference(m.boundary_edges[i].b) - m.reference(m.boundary_edges[i].a));
  }
  return length;
}

// Area between the chords of an edge set and the circle of radius r they are inscribed in, and
// the longest chord.
struct Segments {
  double area = 0.0, longest = 0.0;
};
Segments circular_segments(const Mesh& m, const std::string& tag, double r) {
  Segments s;
  for (Index i : m.edge_set("p." + tag)) {
    const double c = gouge::norm(m.reference(m.boundary_edges[i].b) - m.reference(m.boundary_edges[i].a));
    const double theta = 2.0 * std::asin(0.5 * c / r);
    s.area += 0.5 * r * r * (theta - std::sin(theta));
    s.longest = std::max(s.longest, c);
  }
  return s;
}

// A simply connected composite mesh has 1 + 2 F + B/2 nodes (F elements, B boundary sub-edges):
// Euler's V - E + F = 1 for the corner mesh plus one mid-side node per edge.
void expect_node_count_identity(const Mesh& m) {
  const std::size_t expected = 1 + 2 * m.tri6.size() + m.boundary_edges.size() / 2;
  std::printf("  %u nodes, %zu composite elements, %zu boundary sub-edges: 1 + 2F + B/2 = %zu\n",
              m.node_count(), m.tri6.size(), m.boundary_edges.size(), expected);
  EXPECT_EQ(m.node_count(), expected);
  EXPECT_EQ(m.boundary_edges.size() % 2, 0u);
}

double max_distance_from_circle(const Mesh& m, const std::string& tag, Vec2 c, double r) {
  double worst = 0.0;
  for (Index n : m.node_set("p." + tag))
    worst = std::max(worst, std::abs(gouge::norm(m.reference(n) - c) - r));
  return worst;
}

// Smallest angle (degrees) of the linear sub-triangles.
double smallest_angle(const Mesh& m) {
  double worst = 180.0;
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) {
      const Vec2 a = m.reference(t[k]), b = m.reference(t[(k + 1) % 3]), c = m.reference(t[(k + 2) % 3]);
      const double cosine = gouge::dot(b - a, c - a) / (gouge::norm(b - a) * gouge::norm(c - a));
      worst = std::min(worst, std::acos(std::clamp(cosine, -1.0, 1.0)) * 180.0 / pi);
    }
  }
  return worst;
}

// The unit square with a half-disk tooth of radius r centred on its top side.
ArcPolygon square_with_tooth(double r, double size) {
  ArcPolygon p;
  p.segments.push_back({{0.0, 0.0}, size, {}, false, "bottom"});
  p.segments.push_back({{1.0, 0.0}, size, {}, false, "right"});
  p.segments.push_back({{1.0, 1.0}, size, {}, false, "top"});
  p.segments.push_back({{0.5 + r, 1.0}, size, Vec2{0.5, 1.0}, false, "tooth"});
  p.segments.push_back({{0.5 - r, 1.0}, size, {}, false, "top"});
  p.segments.push_back({{0.0, 1.0}, size, {}, false, "left"});
  return p;
}

TEST(GmshPolygon, SquareWithToothAreaSetsAndArcNodes) {
  const double r = 0.25, h = 0.05;
  const ArcPolygon p = square_with_tooth(r, h);
  const double analytic = 1.0 + 0.5 * pi * r * r;
  EXPECT_NEAR(gouge::arc_polygon_area(p), analytic, 1e-15);
  const BodyMesh b = gouge::mesh_arc_polygon_tri6(p);
  const Mesh m = finalized(b);
  const double area = total_area(m);
  const Segments seg = circular_segments(m, "tooth", r);
  // A chord c cuts off about c^3/(12 r) (1 % more at these c/r), so chords of at most 0.75 h (sub-
  // triangle edges are about h/2) lose at most (arc length) (0.75 h)^2 / (12 r) in all.
  const double bound = 1.01 * pi * r * (0.75 * h) * (0.75 * h) / (12.0 * r);
  std::printf(
      "square with tooth (r = %g, size %g): mesh area %.15f, + circular segments %.3e = %.15f, analytic "
      "%.15f; deficit %.3e <= bound %.3e (longest chord %.4f)\n",
      r, h, area, seg.area, area + seg.area, analytic, analytic - area, bound, seg.longest);
  expect_node_count_identity(m);
  EXPECT_NEAR(area + seg.area, analytic, 1e-12);
  EXPECT_GT(analytic - area, 0.0);
  EXPECT_LE(analytic - area, bound);
  EXPECT_LT(seg.longest, 0.75 * h);

  const double off_circle = max_distance_from_circle(m, "tooth", {0.5, 1.0}, r);
  std::printf("  tooth nodes: %zu, largest distance from the circle %.2e\n", m.node_set("p.tooth").size(),
              off_circle);
  EXPECT_LT(off_circle, 1e-12);
  EXPECT_NEAR(edge_set_length(m, "bottom"), 1.0, 1e-12);
  EXPECT_NEAR(edge_set_length(m, "right"), 1.0, 1e-12);
  EXPECT_NEAR(edge_set_length(m, "left"), 1.0, 1e-12);
  EXPECT_NEAR(edge_set_length(m, "top"), 1.0 - 2.0 * r, 1e-12);
  std::size_t tagged = 0;
  for (const auto& [name, edges] : b.edge_sets) tagged += edges.size();
  EXPECT_EQ(tagged, m.boundary_edges.size());
  for (Index n : m.node_set("p.bottom")) EXPECT_NEAR(m.reference(n).y, 0.0, 1e-15);
  for (Index n : m.node_set("p.right")) EXPECT_NEAR(m.reference(n).x, 1.0, 1e-15);
  EXPECT_EQ(m.node_set("p.all").size(), m.node_count());
  const double angle = smallest_angle(m);
  std::printf("  smallest sub-triangle angle %.1f deg\n", angle);
  EXPECT_GT(angle, 15.0);
}

TEST(GmshPolygon, DiskFromTwoHalfCircles) {
  // A disk of radius R with about 128 boundary sub-edges (PHYSICS.md 7.6 asks for >= 100).
  const double R = 1e-3;
  const double h = 2.0 * pi * R / 64.0;
  ArcPolygon p;
  p.segments.push_back({{R, 0.0}, h, Vec2{0.0, 0.0}, false, "rim"});
  p.segments.push_back({{-R, 0.0}, h, Vec2{0.0, 0.0}, false, "rim"});
  EXPECT_NEAR(gouge::arc_polygon_area(p), pi * R * R, 1e-20);
  const Mesh m = finalized(gouge::mesh_arc_polygon_tri6(p));
  const Segments seg = circular_segments(m, "rim", R);
  const std::size_t edges = m.edge_set("p.rim").size();
  std::printf(
      "disk R = %g, size %.3e: %zu rim sub-edges, mesh area %.12e + segments %.3e = %.12e, analytic %.12e\n",
      R, h, edges, total_area(m), seg.area, total_area(m) + seg.area, pi * R * R);
  expect_node_count_identity(m);
  EXPECT_GE(edges, 100u);
  EXPECT_EQ(edges, m.boundary_edges.size());
  EXPECT_NEAR((total_area(m) + seg.area) / (pi * R * R), 1.0, 1e-12);
  EXPECT_LT(max_distance_from_circle(m, "rim", {0.0, 0.0}, R), 1e-15);
}

TEST(GmshPolygon, QuarterPlateWithHoleClockwiseArc) {
  // Kirsch quarter model: [0, 1]^2 less the quarter disk of radius a at the origin; the hole is a
  // clockwise arc. The chords lie outside the region, so the mesh is larger than the region by the
  // circular segments.
  const double a = 0.1;
  ArcPolygon p;
  p.segments.push_back({{a, 0.0}, a / 20.0, {}, false, "x_axis"});
  p.segments.push_back({{1.0, 0.0}, 0.1, {}, false, "right"});
  p.segments.push_back({{1.0, 1.0}, 0.1, {}, false, "top"});
  p.segments.push_back({{0.0, 1.0}, 0.1, {}, false, "y_axis"});
  p.segments.push_back({{0.0, a}, a / 20.0, Vec2{0.0, 0.0}, true, "hole"});
  const double analytic = 1.0 - 0.25 * pi * a * a;
  EXPECT_NEAR(gouge::arc_polygon_area(p), analytic, 1e-15);
  const Mesh m = finalized(gouge::mesh_arc_polygon_tri6(p));
  const Segments seg = circular_segments(m, "hole", a);
  std::printf(
      "quarter plate with hole a = %g: %zu elements, %zu hole sub-edges (longest %.4f, target about %.4f), "
      "mesh area %.15f - segments %.3e = %.15f, analytic %.15f\n",
      a, m.tri6.size(), m.edge_set("p.hole").size(), seg.longest, a / 40.0, total_area(m), seg.area,
      total_area(m) - seg.area, analytic);
  expect_node_count_identity(m);
  EXPECT_NEAR(total_area(m) - seg.area, analytic, 1e-12);
  EXPECT_LT(max_distance_from_circle(m, "hole", {0.0, 0.0}, a), 1e-15);
  for (Index n : m.node_set("p.x_axis")) EXPECT_EQ(m.reference(n).y, 0.0);
  for (Index n : m.node_set("p.y_axis")) EXPECT_EQ(m.reference(n).x, 0.0);
  EXPECT_NEAR(edge_set_length(m, "x_axis"), 1.0 - a, 1e-12);
  EXPECT_NEAR(edge_set_length(m, "y_axis"), 1.0 - a, 1e-12);
  // About a / 40 sub-edges round the hole: 0.5 pi a / (a / 40) = 63.
  EXPECT_GE(m.edge_set("p.hole").size(), 50u);
}

// The plate of the fault model: width x height with `teeth` half-disk teeth of radius r and gaps
// `gap` centred along its top face (the face towards the gouge).
ArcPolygon toothed_plate(double width, double height, int teeth, double r, double gap, double face_size,
                         double far_size) {
  ArcPolygon p;
  const double pitch = 2.0 * r + gap;
  const double x0 = 0.5 * (width - (teeth * pitch - gap));  // left end of the first tooth
  p.segments.push_back({{0.0, 0.0}, far_size, {}, false, "bottom"});
  p.segments.push_back({{width, 0.0}, far_size, {}, false, "right"});
  p.segments.push_back({{width, height}, face_size, {}, false, "face"});
  for (int k = teeth - 1; k >= 0; --k) {
    const double xc = x0 + r + k * pitch;
    p.segments.push_back({{xc + r, height}, face_size, Vec2{xc, height}, false, "face"});
    p.segments.push_back({{xc - r, height}, face_size, {}, false, "face"});
  }
  p.segments.push_back({{0.0, height}, far_size, {}, false, "left"});
  return p;
}

TEST(GmshPolygon, FaultPlateWithTwoHundredTeeth) {
  // G18: 570 x 250 mm plates, teeth 1.6 mm in diameter with 0.8 mm gaps, about 6,470 composite
  // elements per plate. Element size 0.8 mm on the face (sub-triangle edges about 0.4 mm), growing
  // to 10 mm beyond 10 mm from the face; a node embedded at every tooth centre.
  const double r = 0.8e-3, gap = 0.8e-3, width = 0.570, height = 0.250;
  const int teeth = 200;
  const double face_size = 0.8e-3, far_size = 10e-3;
  const ArcPolygon p = toothed_plate(width, height, teeth, r, gap, face_size, far_size);
  GmshMeshOptions options;
  options.size_fields.push_back({{"face"}, face_size, far_size, 0.0, 10e-3});
  // A sensor node at every tooth centre (on the face's base line, inside the plate).
  const double x0 = 0.5 * (width - (teeth * (2.0 * r + gap) - gap)) + r;
  for (int k = 0; k < teeth; ++k) options.embedded_points.push_back({x0 + k * (2.0 * r + gap), height});
  const auto start = std::chrono::steady_clock::now();
  const BodyMesh b = gouge::mesh_arc_polygon_tri6(p, options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const Mesh m = finalized(b);
  const double analytic = width * height + teeth * 0.5 * pi * r * r;
  // Circular segments of the tooth chords: only the arc edges of the face count.
  double segments = 0.0, longest = 0.0;
  for (Index i : m.edge_set("p.face")) {
    const Vec2 a = m.reference(m.boundary_edges[i].a), c = m.reference(m.boundary_edges[i].b);
    longest = std::max(longest, gouge::norm(c - a));
    if (std::abs(a.y - height) < 1e-12 && std::abs(c.y - height) < 1e-12) continue;  // a flat gap
    const double theta = 2.0 * std::asin(0.5 * gouge::norm(c - a) / r);
    segments += 0.5 * r * r * (theta - std::sin(theta));
  }
  std::printf(
      "plate %g x %g m with %d teeth: %zu composite elements (G18: about 6,470), %u nodes, %zu face "
      "sub-edges (longest %.3f mm), meshed in %.2f s; area %.12e + segments %.3e = %.12e, analytic %.12e; "
      "smallest sub-triangle angle %.1f deg\n",
      width, height, teeth, m.tri6.size(), m.node_count(), m.edge_set("p.face").size(), 1e3 * longest,
      seconds, total_area(m), segments, total_area(m) + segments, analytic, smallest_angle(m));
  RecordProperty("elements", static_cast<int>(m.tri6.size()));
  RecordProperty("seconds", std::to_string(seconds));
  expect_node_count_identity(m);
  EXPECT_NEAR((total_area(m) + segments) / analytic, 1.0, 1e-11);
  EXPECT_GT(m.tri6.size(), 4000u);
  EXPECT_LT(m.tri6.size(), 12000u);
  EXPECT_LT(longest, 0.6e-3);
  EXPECT_LT(seconds, 60.0);
  // Every tooth contributes nodes on its circle, none off it.
  std::size_t on_arcs = 0;
  for (Index n : m.node_set("p.face")) {
    const Vec2 q = m.reference(n);
    if (q.y > height + 1e-12) ++on_arcs;
  }
  EXPECT_GE(on_arcs, static_cast<std::size_t>(3 * teeth));
  const auto& sensors = m.node_set("p.embedded");
  ASSERT_EQ(sensors.size(), static_cast<std::size_t>(teeth));
  for (int k = 0; k < teeth; ++k) {
    EXPECT_EQ(m.reference(sensors[k]).x, options.embedded_points[k].x);
    EXPECT_EQ(m.reference(sensors[k]).y, height);
  }
}

TEST(GmshPolygon, SizeFieldsRefineNearTheirSegments) {
  // Unit square, coarse everywhere (0.2) except near the bottom and the left side (two fields).
  ArcPolygon p;
  p.segments.push_back({{0.0, 0.0}, 0.2, {}, false, "bottom"});
  p.segments.push_back({{1.0, 0.0}, 0.2, {}, false, "right"});
  p.segments.push_back({{1.0, 1.0}, 0.2, {}, false, "top"});
  p.segments.push_back({{0.0, 1.0}, 0.2, {}, false, "left"});
  GmshMeshOptions options;
  options.size_fields.push_back({{"bottom"}, 0.02, 0.2, 0.05, 0.3});
  options.size_fields.push_back({{"left"}, 0.04, 0.2, 0.0, 0.3});
  const Mesh m = finalized(gouge::mesh_arc_polygon_tri6(p, options));
  const Mesh coarse = finalized(gouge::mesh_arc_polygon_tri6(p));
  auto longest_edge = [&](const std::string& tag, double from, double to) {
    double worst = 0.0;
    for (Index i : m.edge_set("p." + tag)) {
      const Vec2 a = m.reference(m.boundary_edges[i].a), b = m.reference(m.boundary_edges[i].b);
      const double s = std::max(a.x, a.y) + std::max(b.x, b.y);
      if (s >= 2.0 * from && s <= 2.0 * to) worst = std::max(worst, gouge::norm(b - a));
    }
    return worst;
  };
  const double bottom = longest_edge("bottom", 0.3, 0.7), left = longest_edge("left", 0.3, 0.7);
  const double right_far = longest_edge("right", 0.6, 1.0);
  std::printf(
      "size fields: %zu elements (%zu without); longest sub-edge on bottom %.4f (field 0.02 -> about 0.01), "
      "left %.4f (0.04 -> about 0.02), right far from both %.4f (0.2 -> about 0.1)\n",
      m.tri6.size(), coarse.tri6.size(), bottom, left, right_far);
  expect_node_count_identity(m);
  EXPECT_NEAR(total_area(m), 1.0, 1e-12);
  EXPECT_LT(bottom, 0.015);
  EXPECT_LT(left, 0.03);
  EXPECT_GT(left, bottom);
  EXPECT_GT(right_far, 0.06);
  EXPECT_GT(m.tri6.size(), 4 * coarse.tri6.size());
}

TEST(GmshPolygon, MidsideNodesOnArcsCanInvertCoarseElements) {
  // A thin strip whose top is a shallow concave (clockwise) arc, meshed with elements much larger
  // than the strip: a mid-side node put on the arc falls below the opposite edge's midpoint.
  const double sagitta = 0.15;
  const double R = (1.0 + sagitta * sagitta) / (2.0 * sagitta);
  ArcPolygon p;
  p.segments.push_back({{0.0, 0.0}, 3.0, {}, false, "bottom"});
  p.segments.push_back({{2.0, 0.0}, 3.0, {}, false, "right"});
  p.segments.push_back({{2.0, 0.2}, 3.0, Vec2{1.0, 0.2 + R - sagitta}, true, "top"});
  p.segments.push_back({{0.0, 0.2}, 3.0, {}, false, "left"});
  const std::string e = error_of([&] { gouge::mesh_arc_polygon_tri6(p); });
  std::printf("coarse mesh of a concave arc: \"%s\"\n", e.c_str());
  EXPECT_CONTAINS(e, "composite element");
  EXPECT_CONTAINS(e, "inverted or degenerate sub-triangle");
  EXPECT_CONTAINS(e, "midside_on_arcs = false");
  GmshMeshOptions straight;
  straight.midside_on_arcs = false;
  const Mesh m = finalized(gouge::mesh_arc_polygon_tri6(p, straight));
  std::printf("  with midside_on_arcs = false: %zu elements, area %.6f (polygon of the corners)\n",
              m.tri6.size(), total_area(m));
  EXPECT_GT(m.tri6.size(), 0u);
}

TEST(GmshPolygon, DeterministicAndThreadSafe) {
  const ArcPolygon p = square_with_tooth(0.2, 0.08);
  const BodyMesh first = gouge::mesh_arc_polygon_tri6(p);
  const BodyMesh second = gouge::mesh_arc_polygon_tri6(p);
  EXPECT_EQ(first.tri6, second.tri6);
  ASSERT_EQ(first.nodes.size(), second.nodes.size());
  bool same = true;
  for (std::size_t n = 0; n < first.nodes.size(); ++n) {
    same = same && first.nodes[n].x == second.nodes[n].x && first.nodes[n].y == second.nodes[n].y;
  }
  EXPECT_TRUE(same);
  std::vector<BodyMesh> results(4);
  std::vector<std::thread> threads;
  for (auto& r : results) threads.emplace_back([&r, &p] { r = gouge::mesh_arc_polygon_tri6(p); });
  for (auto& t : threads) t.join();
  std::printf("square with tooth meshed 6 times (4 at once on threads): %zu elements each\n",
              first.tri6.size());
  for (const auto& r : results) EXPECT_EQ(r.tri6, first.tri6);
}

TEST(GmshPolygon, EmbeddedPointsBecomeNodes) {
  // The tooth's centre (on its base, inside the body), a point inside the tooth and one in the
  // square become corner nodes, listed in order in node set "embedded".
  const ArcPolygon p = square_with_tooth(0.25, 0.05);
  GmshMeshOptions o;
  o.embedded_points = {{0.5, 1.0}, {0.5, 1.2}, {0.3, 0.4}};
  const BodyMesh b = gouge::mesh_arc_polygon_tri6(p, o);
  const Mesh m = finalized(b);
  const auto& set = m.node_set("p.embedded");
  ASSERT_EQ(set.size(), 3u);
  double worst = 0.0;
  for (std::size_t k = 0; k < 3; ++k)
    worst = std::max(worst, gouge::norm(m.reference(set[k]) - o.embedded_points[k]));
  bool corners = true;
  for (Index n : b.node_sets.at("embedded")) {
    bool corner = false;
    for (const auto& t : b.tri6) corner = corner || t[0] == n || t[1] == n || t[2] == n;
    corners = corners && corner;
  }
  std::printf(
      "embedded points: nodes %u, %u, %u; largest distance from the given points %.1e; all corner nodes: "
      "%s\n",
      set[0], set[1], set[2], worst, corners ? "yes" : "no");
  expect_node_count_identity(m);
  EXPECT_EQ(worst, 0.0);
  EXPECT_TRUE(corners);

  auto error_with = [&](std::vector<Vec2> points, const ArcPolygon& polygon) {
    GmshMeshOptions bad;
    bad.embedded_points = std::move(points);
    return error_of([&] { gouge::mesh_arc_polygon_tri6(polygon, bad); });
  };
  EXPECT_CONTAINS(error_with({{0.3, 0.4}, {0.5, 1.3}}, p),
                  "embedded_points[1] = (0.5, 1.3) is outside the region");
  EXPECT_CONTAINS(error_with({{1.5, 0.5}}, p), "embedded_points[0] = (1.5, 0.5) is outside the region");
  EXPECT_CONTAINS(error_with({{1.0, 0.5}}, p), "embedded_points[0] = (1, 0.5) is 0 m from the boundary");
  EXPECT_CONTAINS(error_with({{0.2, 0.2}, {0.3, 0.3}, {0.2, 0.2}}, p),
                  "embedded_points[0] and embedded_points[2] coincide at (0.2, 0.2)");
  ArcPolygon notch = p;
  notch.segments[3].clockwise = true;
  EXPECT_CONTAINS(error_with({{0.5, 0.9}}, notch), "embedded_points[0] = (0.5, 0.9) is outside the region");
  ArcPolygon reserved = p;
  reserved.segments[1].tag = "embedded";
  EXPECT_CONTAINS(error_of([&] { gouge::mesh_arc_polygon_tri6(reserved); }), "segments[1].tag = 'embedded'");
}

TEST(GmshPolygon, LeavesProcessStateAlone) {
  // Gmsh 4.8 changes PATH, PYTHONPATH, the locale and the OpenMP thread count; the mesher puts
  // them back.
  const int threads = omp_get_max_threads();
  omp_set_num_threads(3);
  const std::string locale = std::setlocale(LC_ALL, nullptr);
  const char* path = std::getenv("PATH");
  const std::string path_before = path ? path : "";
  const bool had_pythonpath = std::getenv("PYTHONPATH") != nullptr;
  const BodyMesh b = gouge::mesh_arc_polygon_tri6(square_with_tooth(0.2, 0.1));
  const char* path_after = std::getenv("PATH");
  std::printf("after meshing: OpenMP threads %d (set 3), locale '%s' (was '%s'), PATH %s, PYTHONPATH %s\n",
              omp_get_max_threads(), std::setlocale(LC_ALL, nullptr), locale.c_str(),
              path_after && path_before == path_after ? "unchanged" : "changed",
              (std::getenv("PYTHONPATH") != nullptr) == had_pythonpath ? "unchanged" : "changed");
  EXPECT_EQ(omp_get_max_threads(), 3);
  EXPECT_EQ(std::string(std::setlocale(LC_ALL, nullptr)), locale);
  EXPECT_EQ(path_after ? std::string(path_after) : std::string(), path_before);
  EXPECT_EQ(std::getenv("PYTHONPATH") != nullptr, had_pythonpath);
  EXPECT_GT(b.tri6.size(), 0u);
  omp_set_num_threads(threads);
}

TEST(GmshPolygon, RejectsInvalidInput) {
  const ArcPolygon good = square_with_tooth(0.2, 0.1);
  auto with = [&](auto change) {
    ArcPolygon p = good;
    change(p);
    return p;
  };
  const char* where = "mesh_arc_polygon_tri6: ";
  {
    ArcPolygon p;
    p.segments.push_back({{0.0, 0.0}, 0.1, {}, false, ""});
    p.segments.push_back({{1.0, 0.0}, 0.1, {}, false, ""});
    EXPECT_CONTAINS(error_of([&] { gouge::mesh_arc_polygon_tri6(p); }),
                    "has 2 segments; it needs at least 3");
  }
  EXPECT_CONTAINS(
      error_of([&] { gouge::mesh_arc_polygon_tri6(with([](ArcPolygon& p) { p.segments[2].size = -0.1; })); }),
      std::string(where) + "segments[2].size = -0.1: must be a finite length > 0 m");
  EXPECT_CONTAINS(
      error_of([&] { gouge::mesh_arc_polygon_tri6(with([](ArcPolygon& p) { p.segments[1].size = 0.0; })); }),
      "segments[1].size = 0");
  EXPECT_CONTAINS(
      error_of([&] {
        gouge::mesh_arc_polygon_tri6(with([](ArcPolygon& p) { p.segments[1].start = p.segments[0].start; }));
      }),
      "segments[0] has zero length");
  EXPECT_CONTAINS(
      error_of([&] {
        gouge::mesh_arc_polygon_tri6(with([](ArcPolygon& p) { p.segments[3].arc_center = Vec2{0.51, 1.0}; }));
      }),
      "segments[3] is an arc about (0.51, 1) but its start is 0.19 m and its end 0.21 m");
  // A bow tie: the right side crosses over to the left.
  EXPECT_CONTAINS(
      error_of([&] {
        gouge::mesh_arc_polygon_tri6(with([](ArcPolygon& p) { p.segments[2].start = Vec2{-0.5, 0.6}; }));
      }),
      "cross or touch");
  // Clockwise: reverse the square (straight sides only).
  {
    ArcPolygon p;
    for (Vec2 q : {Vec2{0.0, 0.0}, Vec2{0.0, 1.0}, Vec2{1.0, 1.0}, Vec2{1.0, 0.0}}) {
      p.segments.push_back({q, 0.1, {}, false, ""});
    }
    const std::string e = error_of([&] { gouge::mesh_arc_polygon_tri6(p); });
    EXPECT_CONTAINS(e, "the boundary is clockwise (enclosed signed area -1 m^2)");
    EXPECT_NEAR(gouge::arc_polygon_area(p), -1.0, 1e-15);
  }
  // The tooth swept the other way round becomes a notch of the same radius: still valid, and the
  // area shrinks by a half disk.
  const ArcPolygon notch = with([](ArcPolygon& p) { p.segments[3].clockwise = true; });
  EXPECT_NEAR(gouge::arc_polygon_area(notch), 1.0 - 0.5 * pi * 0.04, 1e-15);
  EXPECT_CONTAINS(
      error_of([&] { gouge::mesh_arc_polygon_tri6(with([](ArcPolygon& p) { p.segments[0].tag = "all"; })); }),
      "segments[0].tag = 'all'");
  EXPECT_CONTAINS(error_of([&] {
                    gouge::mesh_arc_polygon_tri6(with([](ArcPolygon& p) {
                      p.segments[0].start.x = std::numeric_limits<double>::quiet_NaN();
                    }));
                  }),
                  "segments[0].start = (nan, 0)");
  GmshMeshOptions o;
  o.algorithm = 3;
  EXPECT_CONTAINS(error_of([&] { gouge::mesh_arc_polygon_tri6(good, o); }), "algorithm = 3");
  o = {};
  o.size_fields.push_back({{"nowhere"}, 0.01, 0.1, 0.0, 0.2});
  EXPECT_CONTAINS(error_of([&] { gouge::mesh_arc_polygon_tri6(good, o); }),
                  "size_fields[0].tags names 'nowhere', which is not the tag of any segment");
  o.size_fields[0] = {{"tooth"}, 0.01, 0.1, 0.2, 0.2};
  EXPECT_CONTAINS(error_of([&] { gouge::mesh_arc_polygon_tri6(good, o); }),
                  "size_fields[0].dist_max = 0.2: must be finite and > dist_min = 0.2 m");
  o.size_fields[0] = {{"tooth"}, 0.1, 0.01, 0.0, 0.2};
  EXPECT_CONTAINS(error_of([&] { gouge::mesh_arc_polygon_tri6(good, o); }), "size_fields[0].size_max = 0.01");
  o.size_fields[0] = {{"tooth"}, 0.0, 0.1, 0.0, 0.2};
  EXPECT_CONTAINS(error_of([&] { gouge::mesh_arc_polygon_tri6(good, o); }), "size_fields[0].size_min = 0");
}

}  // namespace
