// Tests of the structured mesh generators (gouge/mesh/generators.hpp): node, element and boundary
// edge counts worked out by hand, areas against the analytic ones (exact, or with the known chord
// error), node sets on the right lines, edge sets that sum to the side lengths with the body on
// their left, mid-side nodes where they belong, the 12-gon grain of G18, and perturbed meshes that
// stay valid. Every mesh is added to a Mesh and finalized, which validates it.
#include "gouge/mesh/generators.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "../support/errors.hpp"
#include "gouge/core/error.hpp"

namespace {

using gouge::BodyKind;
using gouge::BodyMesh;
using gouge::Index;
using gouge::Mesh;
using gouge::Vec2;

constexpr double pi = std::numbers::pi;

using gouge::test::error_of;

Mesh finalized(const BodyMesh& body) {
  Mesh m;
  m.add_body("b", BodyKind::block, 0, body);
  m.finalize();
  return m;
}

double total_area(const Mesh& m) {
  double a = 0.0;
  for (const auto& t : m.triangles)
    a += gouge::signed_area(m.reference(t[0]), m.reference(t[1]), m.reference(t[2]));
  return a;
}

// Sum of the edge lengths of an edge set; also checks that the outward normal of every edge
// (body on the left) satisfies `outward(midpoint, normal)`.
template <typename Outward>
double edge_set_length(const Mesh& m, const std::string& name, Outward outward) {
  double length = 0.0;
  for (Index i : m.edge_set("b." + name)) {
    const auto& e = m.boundary_edges[i];
    const Vec2 a = m.reference(e.a), b = m.reference(e.b);
    const Vec2 normal{b.y - a.y, a.x - b.x};
    EXPECT_TRUE(outward(0.5 * (a + b), normal)) << name << " edge " << e.a << "-" << e.b;
    length += gouge::norm(b - a);
  }
  return length;
}

// Largest distance of a composite element's mid-side node from its edge midpoint.
double midside_offset(const BodyMesh& b) {
  double worst = 0.0;
  for (const auto& t : b.tri6) {
    for (int k = 0; k < 3; ++k) {
      const Vec2 mid = 0.5 * (b.nodes[t[k]] + b.nodes[t[(k + 1) % 3]]);
      worst = std::max(worst, gouge::norm(b.nodes[t[3 + k]] - mid));
    }
  }
  return worst;
}

void check_rectangle(const BodyMesh& body, int order, double w, double h, int nx, int ny) {
  const Mesh m = finalized(body);
  const int NX = order * nx, NY = order * ny;
  const std::size_t nodes = static_cast<std::size_t>((NX + 1) * (NY + 1));
  std::printf(
      "rectangle order %d, %d x %d on %g x %g: %u nodes (expected %zu), %zu elements, %zu boundary edges "
      "(expected %d), area %.15g (expected %.15g)\n",
      order, nx, ny, w, h, m.node_count(), nodes, order == 1 ? m.tri3.size() : m.tri6.size(),
      m.boundary_edges.size(), 2 * (NX + NY), total_area(m), w * h);
  EXPECT_EQ(m.node_count(), nodes);
  EXPECT_EQ(order == 1 ? m.tri3.size() : m.tri6.size(), static_cast<std::size_t>(2 * nx * ny));
  EXPECT_EQ(m.triangles.size(), static_cast<std::size_t>(2 * NX * NY));
  EXPECT_EQ(m.boundary_edges.size(), static_cast<std::size_t>(2 * (NX + NY)));
  EXPECT_NEAR(total_area(m), w * h, 1e-15 * static_cast<double>(m.triangles.size()) * w * h);  // round-off

  struct Side {
    const char* name;
    std::size_t count;
    bool (*on)(Vec2, double, double);
  };
  const Side sides[] = {
      {"left", static_cast<std::size_t>(NY + 1), [](Vec2 p, double, double) { return p.x == 0.0; }},
      {"right", static_cast<std::size_t>(NY + 1), [](Vec2 p, double ww, double) { return p.x == ww; }},
      {"bottom", static_cast<std::size_t>(NX + 1), [](Vec2 p, double, double) { return p.y == 0.0; }},
      {"top", static_cast<std::size_t>(NX + 1), [](Vec2 p, double, double hh) { return p.y == hh; }}};
  for (const Side& s : sides) {
    const auto& set = m.node_set(std::string("b.") + s.name);
    EXPECT_EQ(set.size(), s.count) << s.name;
    for (Index n : set) EXPECT_TRUE(s.on(m.reference(n), w, h)) << s.name << " node " << n;
    // Exactly the nodes on that line are in the set.
    std::size_t on_line = 0;
    for (Index n = 0; n < m.node_count(); ++n) on_line += s.on(m.reference(n), w, h) ? 1 : 0;
    EXPECT_EQ(on_line, s.count) << s.name;
  }
  EXPECT_EQ(m.node_set("b.all").size(), nodes);
  const double tol = 1e-14 * (w + h);
  EXPECT_NEAR(edge_set_length(m, "left", [](Vec2, Vec2 n) { return n.x < 0.0 && n.y == 0.0; }), h, tol);
  EXPECT_NEAR(edge_set_length(m, "right", [](Vec2, Vec2 n) { return n.x > 0.0 && n.y == 0.0; }), h, tol);
  EXPECT_NEAR(edge_set_length(m, "bottom", [](Vec2, Vec2 n) { return n.y < 0.0 && n.x == 0.0; }), w, tol);
  EXPECT_NEAR(edge_set_length(m, "top", [](Vec2, Vec2 n) { return n.y > 0.0 && n.x == 0.0; }), w, tol);
  EXPECT_EQ(m.edge_set("b.left").size(), static_cast<std::size_t>(NY));
  EXPECT_EQ(m.edge_set("b.bottom").size(), static_cast<std::size_t>(NX));
}

TEST(Generators, RectangleTri3CountsAreaAndSets) {
  check_rectangle(gouge::rectangle_tri3(2.0, 1.0, 4, 3), 1, 2.0, 1.0, 4, 3);
  check_rectangle(gouge::rectangle_tri3(0.3, 0.7, 1, 1), 1, 0.3, 0.7, 1, 1);
  check_rectangle(gouge::rectangle_tri3(50e-3, 1e-3, 200, 4), 1, 50e-3, 1e-3, 200, 4);
}

TEST(Generators, RectangleTri6CountsAreaSetsAndMidsideNodes) {
  const BodyMesh b = gouge::rectangle_tri6(2.0, 1.0, 4, 3);
  check_rectangle(b, 2, 2.0, 1.0, 4, 3);
  check_rectangle(gouge::rectangle_tri6(0.3, 0.7, 1, 1), 2, 0.3, 0.7, 1, 1);
  const double offset = midside_offset(b);
  std::printf("rectangle_tri6: largest mid-side node offset from its edge midpoint %.3e (expected 0)\n",
              offset);
  EXPECT_LT(offset, 1e-15);
}

TEST(Generators, RectangleDiagonalsAlternate) {
  // On 2 x 2 cells the alternating diagonals all meet at the centre node: 8 triangles there.
  const BodyMesh b = gouge::rectangle_tri3(2.0, 2.0, 2, 2);
  const Index centre = 4;
  ASSERT_EQ(b.nodes[centre].x, 1.0);
  ASSERT_EQ(b.nodes[centre].y, 1.0);
  const auto count = std::count_if(b.tri3.begin(), b.tri3.end(), [&](const gouge::Tri3& t) {
    return std::find(t.begin(), t.end(), centre) != t.end();
  });
  std::printf("rectangle_tri3 2 x 2: %td triangles at the centre node (expected 8)\n", count);
  EXPECT_EQ(count, 8);
}

TEST(Generators, RectangleRejectsBadArguments) {
  EXPECT_CONTAINS(error_of([] { gouge::rectangle_tri3(0.0, 1.0, 2, 2); }), "rectangle_tri3: width = 0");
  EXPECT_CONTAINS(error_of([] { gouge::rectangle_tri3(1.0, -2.0, 2, 2); }), "height = -2");
  EXPECT_CONTAINS(
      error_of([] { gouge::rectangle_tri6(1.0, std::numeric_limits<double>::quiet_NaN(), 2, 2); }),
      "rectangle_tri6: height = nan");
  const std::string nx = error_of([] { gouge::rectangle_tri3(1.0, 1.0, 0, 2); });
  EXPECT_CONTAINS(nx, "nx = 0");
  EXPECT_CONTAINS(nx, "[1, 100000]");
  EXPECT_CONTAINS(error_of([] { gouge::rectangle_tri6(1.0, 1.0, 2, -1); }), "ny = -1");
  EXPECT_CONTAINS(error_of([] { gouge::rectangle_tri6(1.0, 1.0, 100000, 100000); }), "at most");
}

TEST(Generators, Grain12gonMatchesThePaper) {
  const double d = 1.2e-3, R = 0.5 * d;
  const BodyMesh b = gouge::grain_12gon(d);
  const Mesh m = finalized(b);
  const double ratio = total_area(m) / (pi * R * R);
  const double expected = 12.0 / (2.0 * pi) * std::sin(pi / 6.0);
  std::printf(
      "grain_12gon(%g): %u nodes (expected 19), %zu triangles (24), %zu boundary edges (12), area / circle "
      "%.15f (expected %.15f)\n",
      d, m.node_count(), m.tri3.size(), m.boundary_edges.size(), ratio, expected);
  EXPECT_EQ(m.node_count(), 19u);
  EXPECT_EQ(m.tri3.size(), 24u);
  EXPECT_EQ(m.boundary_edges.size(), 12u);
  EXPECT_NEAR(ratio, expected, 1e-14);
  EXPECT_NEAR(ratio, 0.955, 5e-4);

  // Areas of the three kinds of triangle: 0.866, 1 and 1.134 times the mean (rho = R/2).
  double amin = 1e300, amax = 0.0, hmin = 1e300, hmax = 0.0;
  const double mean = total_area(m) / 24.0;
  for (const auto& t : b.tri3) {
    const Vec2 p[3] = {b.nodes[t[0]], b.nodes[t[1]], b.nodes[t[2]]};
    const double a = gouge::signed_area(p[0], p[1], p[2]);
    amin = std::min(amin, a / mean);
    amax = std::max(amax, a / mean);
    double longest = 0.0;
    for (int k = 0; k < 3; ++k) longest = std::max(longest, gouge::norm(p[(k + 1) % 3] - p[k]));
    const double altitude = 2.0 * a / longest;  // the smallest altitude of the triangle
    hmin = std::min(hmin, altitude / R);
    hmax = std::max(hmax, altitude / R);
  }
  std::printf(
      "grain_12gon: triangle area / mean in [%.4f, %.4f] (expected [0.8660, 1.1340]); smallest altitude / R "
      "in [%.4f, %.4f] (expected about [0.40, 0.46])\n",
      amin, amax, hmin, hmax);
  EXPECT_NEAR(amin, std::sqrt(3.0) / 2.0, 1e-12);
  EXPECT_NEAR(amax, 2.0 - std::sqrt(3.0) / 2.0, 1e-12);
  EXPECT_GT(hmin, 0.40);
  EXPECT_LT(hmax, 0.47);

  // Boundary: the 12 nodes on the circle, 12 edges of length 2 R sin 15 deg, body on the left.
  const double perimeter =
      edge_set_length(m, "boundary", [](Vec2 mid, Vec2 n) { return gouge::dot(mid, n) > 0.0; });
  EXPECT_NEAR(perimeter, 24.0 * R * std::sin(pi / 12.0), 1e-15);
  EXPECT_EQ(m.edge_set("b.boundary").size(), 12u);
  for (Index n = 7; n < 19; ++n) EXPECT_NEAR(gouge::norm(b.nodes[n]), R, 1e-18);
  for (Index n = 1; n < 7; ++n) EXPECT_NEAR(gouge::norm(b.nodes[n]), 0.5 * R, 1e-18);
  EXPECT_EQ(m.node_set("b.all").size(), 19u);

  EXPECT_CONTAINS(error_of([] { gouge::grain_12gon(0.0); }), "grain_12gon: diameter = 0");
  EXPECT_CONTAINS(error_of([] { gouge::grain_12gon(-1e-3); }), "must be a finite length > 0");
}

void check_quarter_annulus(int order, int nr, int nh) {
  const double a = 1.0, b = 2.0;
  const BodyMesh body =
      order == 1 ? gouge::quarter_annulus_tri3(a, b, nr, nh) : gouge::quarter_annulus_tri6(a, b, nr, nh);
  const Mesh m = finalized(body);
  const int NR = order * nr, N = order * nh;
  const double exact = pi * (b * b - a * a) / 4.0;
  const double discrete = 0.5 * (b * b - a * a) * N * std::sin(pi / (2.0 * N));
  const double chord_error = std::pow(pi / (2.0 * N), 2) / 6.0;
  const double area = total_area(m);
  std::printf(
      "quarter annulus order %d, %d x %d: %u nodes (expected %d), %zu triangles (%d), %zu boundary edges "
      "(%d); area %.15f, polygon formula %.15f, analytic %.15f, relative error %.4e (chord estimate %.4e)\n",
      order, nr, nh, m.node_count(), (NR + 1) * (N + 1), m.triangles.size(), 2 * NR * N,
      m.boundary_edges.size(), 2 * (NR + N), area, discrete, exact, 1.0 - area / exact, chord_error);
  EXPECT_EQ(m.node_count(), static_cast<Index>((NR + 1) * (N + 1)));
  EXPECT_EQ(m.triangles.size(), static_cast<std::size_t>(2 * NR * N));
  EXPECT_EQ(m.boundary_edges.size(), static_cast<std::size_t>(2 * (NR + N)));
  EXPECT_NEAR(area, discrete, 1e-13);
  EXPECT_NEAR((1.0 - area / exact) / chord_error, 1.0, 0.01);

  for (Index n : m.node_set("b.inner")) EXPECT_NEAR(gouge::norm(m.reference(n)), a, 1e-15);
  for (Index n : m.node_set("b.outer")) EXPECT_NEAR(gouge::norm(m.reference(n)), b, 1e-15);
  for (Index n : m.node_set("b.x_axis")) EXPECT_EQ(m.reference(n).y, 0.0);
  for (Index n : m.node_set("b.y_axis")) EXPECT_EQ(m.reference(n).x, 0.0);
  EXPECT_EQ(m.node_set("b.inner").size(), static_cast<std::size_t>(N + 1));
  EXPECT_EQ(m.node_set("b.x_axis").size(), static_cast<std::size_t>(NR + 1));
  // Every node lies on its circle r = a + (b - a) i / NR.
  for (Index n = 0; n < m.node_count(); ++n) {
    const double s = (gouge::norm(m.reference(n)) - a) / (b - a) * NR;
    EXPECT_NEAR(s, std::round(s), 1e-12) << "node " << n;
  }
  const double chord_factor = 2.0 * N * std::sin(pi / (4.0 * N));  // polygon length / radius
  EXPECT_NEAR(edge_set_length(m, "inner", [](Vec2 p, Vec2 n) { return gouge::dot(p, n) < 0.0; }),
              a * chord_factor, 1e-14);
  EXPECT_NEAR(edge_set_length(m, "outer", [](Vec2 p, Vec2 n) { return gouge::dot(p, n) > 0.0; }),
              b * chord_factor, 1e-14);
  EXPECT_NEAR(edge_set_length(m, "x_axis", [](Vec2, Vec2 n) { return n.y < 0.0 && n.x == 0.0; }), b - a,
              1e-14);
  EXPECT_NEAR(edge_set_length(m, "y_axis", [](Vec2, Vec2 n) { return n.x < 0.0 && n.y == 0.0; }), b - a,
              1e-14);
}

TEST(Generators, QuarterAnnulusTri3) {
  check_quarter_annulus(1, 10, 10);
  check_quarter_annulus(1, 3, 7);
}

TEST(Generators, QuarterAnnulusTri6) {
  check_quarter_annulus(2, 10, 10);
  check_quarter_annulus(2, 1, 2);
}

TEST(Generators, QuarterAnnulusAreaConverges) {
  double previous = 0.0;
  for (int n : {4, 8, 16, 32}) {
    const Mesh m = finalized(gouge::quarter_annulus_tri3(1.0, 2.0, n, n));
    const double error = 1.0 - total_area(m) / (0.75 * pi);
    std::printf("quarter_annulus_tri3 %d x %d: relative area error %.4e%s\n", n, n, error,
                previous > 0.0
                    ? fmt::format(" (ratio to previous {:.4f}, expected 4)", previous / error).c_str()
                    : "");
    if (previous > 0.0) {
      EXPECT_NEAR(previous / error, 4.0, 0.03);  // second order, with a (pi/2n)^4 term
    }
    previous = error;
  }
}

TEST(Generators, QuarterAnnulusRejectsBadArguments) {
  EXPECT_CONTAINS(error_of([] { gouge::quarter_annulus_tri3(2.0, 1.0, 4, 4); }),
                  "r_outer = 1 m: must be greater than r_inner = 2 m");
  EXPECT_CONTAINS(error_of([] { gouge::quarter_annulus_tri6(0.0, 1.0, 4, 4); }), "r_inner = 0");
  EXPECT_CONTAINS(error_of([] { gouge::quarter_annulus_tri6(1.0, 2.0, 0, 4); }), "n_radial = 0");
  EXPECT_CONTAINS(error_of([] { gouge::quarter_annulus_tri3(1.0, 2.0, 4, 0); }), "n_hoop = 0");
}

void check_cook(int order, int n) {
  const BodyMesh body = order == 1 ? gouge::cook_membrane_tri3(n) : gouge::cook_membrane_tri6(n);
  const Mesh m = finalized(body);
  // Area by hand: triangles (0,0)-(48,44)-(48,60) and (0,0)-(48,60)-(0,44).
  const double exact = 0.5 * std::abs(48.0 * 60.0 - 44.0 * 48.0) + 0.5 * std::abs(48.0 * 44.0 - 60.0 * 0.0);
  const int N = order * n;
  std::printf(
      "cook_membrane order %d, n = %d: %u nodes (expected %d), %zu triangles (%d), %zu boundary edges (%d), "
      "area %.12f (expected %.12f = 1440)\n",
      order, n, m.node_count(), (N + 1) * (N + 1), m.triangles.size(), 2 * N * N, m.boundary_edges.size(),
      4 * N, total_area(m), exact);
  EXPECT_EQ(m.node_count(), static_cast<Index>((N + 1) * (N + 1)));
  EXPECT_EQ(m.triangles.size(), static_cast<std::size_t>(2 * N * N));
  EXPECT_EQ(m.boundary_edges.size(), static_cast<std::size_t>(4 * N));
  EXPECT_NEAR(total_area(m), exact, 1e-11);
  const auto& tip = m.node_set("b.tip");
  ASSERT_EQ(tip.size(), 1u);
  EXPECT_EQ(m.reference(tip[0]).x, 48.0);
  EXPECT_EQ(m.reference(tip[0]).y, 60.0);
  for (Index v : m.node_set("b.left")) EXPECT_EQ(m.reference(v).x, 0.0);
  for (Index v : m.node_set("b.right")) EXPECT_EQ(m.reference(v).x, 48.0);
  EXPECT_EQ(m.node_set("b.left").size(), static_cast<std::size_t>(N + 1));
  EXPECT_EQ(m.node_set("b.right").size(), static_cast<std::size_t>(N + 1));
  EXPECT_NEAR(edge_set_length(m, "left", [](Vec2, Vec2 nn) { return nn.x < 0.0 && nn.y == 0.0; }), 44.0,
              1e-12);
  EXPECT_NEAR(edge_set_length(m, "right", [](Vec2, Vec2 nn) { return nn.x > 0.0 && nn.y == 0.0; }), 16.0,
              1e-12);
  EXPECT_NEAR(edge_set_length(m, "bottom", [](Vec2, Vec2 nn) { return nn.y < 0.0; }), std::hypot(48.0, 44.0),
              1e-12);
  EXPECT_NEAR(edge_set_length(m, "top", [](Vec2, Vec2 nn) { return nn.y > 0.0; }), std::hypot(48.0, 16.0),
              1e-12);
  if (order == 2) {
    const double offset = midside_offset(body);
    std::printf("cook_membrane_tri6: largest mid-side node offset from its edge midpoint %.3e (expected 0)\n",
                offset);
    EXPECT_LT(offset, 1e-13);
  }
}

TEST(Generators, CookMembraneTri3) {
  for (int n : {1, 2, 4, 16}) check_cook(1, n);
}

TEST(Generators, CookMembraneTri6) {
  for (int n : {1, 2, 4, 16}) check_cook(2, n);
  EXPECT_CONTAINS(error_of([] { gouge::cook_membrane_tri6(0); }), "cook_membrane_tri6: n = 0");
}

// Largest displacement of a node, and the largest of a boundary node, between two meshes.
struct Moves {
  double interior = 0.0, boundary = 0.0;
};
Moves moves(const BodyMesh& before, const BodyMesh& after) {
  Mesh m = finalized(before);
  std::vector<char> on_boundary(before.nodes.size(), 0);
  for (const auto& e : m.boundary_edges) on_boundary[e.a] = on_boundary[e.b] = 1;
  Moves out;
  for (std::size_t n = 0; n < before.nodes.size(); ++n) {
    double& worst = on_boundary[n] ? out.boundary : out.interior;
    worst = std::max(worst, gouge::norm(after.nodes[n] - before.nodes[n]));
  }
  return out;
}

TEST(Generators, PerturbTri3StaysValid) {
  const BodyMesh base = gouge::rectangle_tri3(1.0, 1.0, 8, 8);
  const BodyMesh p = gouge::perturb(base, 0.3, 42);
  const Mesh m = finalized(p);
  const Moves mv = moves(base, p);
  std::printf(
      "perturb rectangle_tri3 8 x 8 by 0.3: largest interior move %.4f (h = 0.125, bound 0.0375), boundary "
      "move %.1e (expected 0), area %.15f (expected 1)\n",
      mv.interior, mv.boundary, total_area(m));
  EXPECT_GT(mv.interior, 0.01);
  EXPECT_LE(mv.interior, 0.3 * 0.125 + 1e-15);
  EXPECT_EQ(mv.boundary, 0.0);
  EXPECT_NEAR(total_area(m), 1.0, 1e-14);
  // Reproducible from the seed; another seed gives another mesh.
  const BodyMesh again = gouge::perturb(base, 0.3, 42);
  const BodyMesh other = gouge::perturb(base, 0.3, 43);
  bool same = true, differs = false;
  for (std::size_t n = 0; n < p.nodes.size(); ++n) {
    same = same && again.nodes[n].x == p.nodes[n].x && again.nodes[n].y == p.nodes[n].y;
    differs = differs || other.nodes[n].x != p.nodes[n].x;
  }
  EXPECT_TRUE(same);
  EXPECT_TRUE(differs);
  EXPECT_EQ(p.node_sets, base.node_sets);
  EXPECT_EQ(p.edge_sets, base.edge_sets);
  EXPECT_EQ(p.tri3, base.tri3);
}

TEST(Generators, PerturbTri6StaysValidWithMidsideNodesAtMidpoints) {
  const BodyMesh base = gouge::rectangle_tri6(2.0, 1.0, 6, 4);
  const BodyMesh p = gouge::perturb(base, 0.45, 7);
  const Mesh m = finalized(p);
  const Moves mv = moves(base, p);
  const double offset = midside_offset(p);
  std::printf(
      "perturb rectangle_tri6 6 x 4 by 0.45: largest interior move %.4f, boundary move %.1e, mid-side offset "
      "%.1e, area %.15f (expected 2)\n",
      mv.interior, mv.boundary, offset, total_area(m));
  EXPECT_GT(mv.interior, 0.02);
  EXPECT_EQ(mv.boundary, 0.0);
  EXPECT_LT(offset, 1e-15);
  EXPECT_NEAR(total_area(m), 2.0, 1e-14);

  // Curved boundary: mid-side nodes on the arcs stay there; the area does not change.
  const BodyMesh annulus = gouge::quarter_annulus_tri6(1.0, 2.0, 4, 6);
  const double area0 = total_area(finalized(annulus));
  const BodyMesh pa = gouge::perturb(annulus, 0.5, 11);
  const Mesh ma = finalized(pa);
  const Moves mva = moves(annulus, pa);
  std::printf(
      "perturb quarter_annulus_tri6 4 x 6 by 0.5: largest interior move %.4f, boundary move %.1e, area "
      "%.15f (before %.15f)\n",
      mva.interior, mva.boundary, total_area(ma), area0);
  EXPECT_GT(mva.interior, 0.01);
  EXPECT_EQ(mva.boundary, 0.0);
  EXPECT_NEAR(total_area(ma), area0, 1e-13);
}

TEST(Generators, PerturbRejectsBadAmplitude) {
  const BodyMesh base = gouge::rectangle_tri3(1.0, 1.0, 2, 2);
  EXPECT_CONTAINS(error_of([&] { gouge::perturb(base, 0.6, 1); }),
                  "perturb: amplitude_fraction = 0.6: must be in [0, 0.5]");
  EXPECT_CONTAINS(error_of([&] { gouge::perturb(base, -0.1, 1); }), "amplitude_fraction = -0.1");
  BodyMesh broken = base;
  broken.tri3[0][1] = 99;
  EXPECT_CONTAINS(error_of([&] { gouge::perturb(broken, 0.1, 1); }), "names node 99");
}

}  // namespace
