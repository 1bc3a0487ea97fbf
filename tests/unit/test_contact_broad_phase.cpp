// Tests of the contact triangles and of the broad phase (PHYSICS.md 5.2): the cell sort finds
// exactly the pairs of an all-pairs search on random packings of disks and of irregular triangles
// of very different sizes (100 seeds each), never a pair within one body or sharing a node, the
// same list for any number of threads, and a list that stays complete while nodes move less than
// half the skin.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <numbers>

#include "../verification/test_contact_support.hpp"
#include "gouge/contact/broad_phase.hpp"
#include "gouge/contact/contact_triangles.hpp"
#include "gouge/core/rng.hpp"
#include "gouge/mesh/generators.hpp"

namespace {

using namespace gouge;

// Random grains (12-gons of diameter 1.2 or 1.6 mm, random orientation) in a box, overlapping
// at random, and ring-meshed disks.
Mesh disk_packing(std::uint64_t seed) {
  Rng rng(seed);
  Mesh mesh;
  const int grains = 40 + static_cast<int>(rng.below(40));
  for (int g = 0; g < grains; ++g) {
    const double d = rng.uniform() < 0.5 ? 1.2e-3 : 1.6e-3;
    BodyMesh body = contact_test::rotated(grain_12gon(d), rng.uniform(0.0, 2.0 * std::numbers::pi));
    mesh.add_body(fmt::format("g{}", g), BodyKind::grain, 0, body,
                  {rng.uniform(0.0, 12e-3), rng.uniform(0.0, 8e-3)});
  }
  for (int g = 0; g < 3; ++g) {
    mesh.add_body(fmt::format("d{}", g), BodyKind::grain, 0,
                  contact_test::disk_tri3(rng.uniform(0.5e-3, 2e-3), 3 + static_cast<int>(rng.below(4))),
                  {rng.uniform(0.0, 12e-3), rng.uniform(0.0, 8e-3)});
  }
  mesh.finalize();
  return mesh;
}

// Bodies that are single irregular triangles, with sizes spread over a factor of 30 (several size
// classes), plus a few perturbed rectangles.
Mesh triangle_packing(std::uint64_t seed) {
  Rng rng(seed);
  Mesh mesh;
  const int count = 80 + static_cast<int>(rng.below(80));
  for (int k = 0; k < count; ++k) {
    const double size = 0.2e-3 * std::pow(30.0, rng.uniform() * rng.uniform());
    BodyMesh body;
    for (int v = 0; v < 3; ++v) {
      const double a = 2.0 * std::numbers::pi * (v + rng.uniform(-0.3, 0.3)) / 3.0;
      const double r = size * rng.uniform(0.3, 1.0);
      body.nodes.push_back({r * std::cos(a), r * std::sin(a)});
    }
    body.tri3.push_back({0, 1, 2});
    mesh.add_body(fmt::format("t{}", k), BodyKind::grain, 0, body,
                  {rng.uniform(0.0, 10e-3), rng.uniform(0.0, 10e-3)});
  }
  for (int k = 0; k < 3; ++k) {
    mesh.add_body(fmt::format("r{}", k), BodyKind::plate, 0,
                  perturb(rectangle_tri3(4e-3, 1e-3, 8, 2), 0.3, seed + static_cast<std::uint64_t>(k)),
                  {rng.uniform(0.0, 8e-3), rng.uniform(0.0, 9e-3)});
  }
  mesh.finalize();
  return mesh;
}

void expect_same_as_all_pairs(const Mesh& mesh, double margin, std::uint64_t seed, std::size_t& total,
                              int& max_classes) {
  const ContactTriangles ct = build_contact_triangles(mesh);
  BroadPhase bp;
  std::vector<CandidatePair> pairs;
  bp.find_pairs(ct, mesh.x0.data(), mesh.y0.data(), margin, pairs);
  max_classes = std::max(max_classes, bp.class_count());
  for (const CandidatePair& p : pairs) {
    ASSERT_LT(p.first, p.second);
    ASSERT_NE(ct.body[p.first], ct.body[p.second]) << "same-body pair, seed " << seed;
    for (Index u : ct.nodes[p.first]) {
      for (Index v : ct.nodes[p.second]) ASSERT_NE(u, v) << "node-sharing pair, seed " << seed;
    }
  }
  std::sort(pairs.begin(), pairs.end());
  ASSERT_TRUE(std::adjacent_find(pairs.begin(), pairs.end()) == pairs.end())
      << "duplicate pair, seed " << seed;
  const std::vector<CandidatePair> reference = all_pairs_search(ct, mesh.x0.data(), mesh.y0.data(), margin);
  ASSERT_EQ(pairs.size(), reference.size()) << "seed " << seed;
  ASSERT_TRUE(pairs == reference) << "seed " << seed;
  total += pairs.size();
}

TEST(ContactTriangles, GrainHasTwelveContactTrianglesWithOneBoundaryEdgeEach) {
  Mesh mesh;
  mesh.add_body("g", BodyKind::grain, 0, grain_12gon(1.2e-3));
  mesh.add_body("r", BodyKind::plate, 0, rectangle_tri3(4e-3, 1e-3, 4, 2), {0.0, -2e-3});
  mesh.finalize();
  const ContactTriangles ct = build_contact_triangles(mesh);
  Index grain = 0;
  for (Index i = 0; i < ct.size(); ++i) {
    if (ct.body[i] != 0) continue;
    ++grain;
    EXPECT_EQ(ct.edge_begin[i + 1] - ct.edge_begin[i], 1u);
  }
  EXPECT_EQ(grain, 12u);
  // Every triangle with a boundary edge, and no other.
  std::vector<Index> with_edge;
  for (const BoundaryEdge& e : mesh.boundary_edges) with_edge.push_back(e.triangle);
  std::sort(with_edge.begin(), with_edge.end());
  with_edge.erase(std::unique(with_edge.begin(), with_edge.end()), with_edge.end());
  EXPECT_EQ(ct.triangle, with_edge);
  EXPECT_EQ(ct.boundary_edge_count(), mesh.boundary_edges.size());
  EXPECT_LT(ct.size(), mesh.triangles.size());
}

TEST(ContactBroadPhase, EqualsAllPairsSearchOnRandomDiskPackings) {
  std::size_t total = 0;
  int classes = 0;
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    const Mesh mesh = disk_packing(seed);
    expect_same_as_all_pairs(mesh, 0.05e-3, seed, total, classes);
    if (HasFatalFailure()) return;
  }
  std::printf(
      "disk packings: %zu candidate pairs over 100 seeds, equal to the all-pairs search; %d size classes\n",
      total, classes);
}

TEST(ContactBroadPhase, EqualsAllPairsSearchOnRandomTrianglePackings) {
  std::size_t total = 0;
  int classes = 0;
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    const Mesh mesh = triangle_packing(seed);
    expect_same_as_all_pairs(mesh, seed % 3 == 0 ? 0.0 : 0.1e-3, seed, total, classes);
    if (HasFatalFailure()) return;
  }
  EXPECT_GE(classes, 3);
  std::printf(
      "triangle packings: %zu candidate pairs over 100 seeds, equal to the all-pairs search; up to %d "
      "size classes\n",
      total, classes);
}

TEST(ContactBroadPhase, SameListForAnyNumberOfThreads) {
  const Mesh mesh = disk_packing(7);
  const ContactTriangles ct = build_contact_triangles(mesh);
  BroadPhase bp;
  std::vector<CandidatePair> one, two;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  bp.find_pairs(ct, mesh.x0.data(), mesh.y0.data(), 0.05e-3, one);
  omp_set_num_threads(2);
  bp.find_pairs(ct, mesh.x0.data(), mesh.y0.data(), 0.05e-3, two);
  omp_set_num_threads(saved);
  EXPECT_TRUE(one == two);
}

// True if two triangles overlap (separating-axis test on the six edge normals).
bool triangles_overlap(const std::array<Vec2, 3>& p, const std::array<Vec2, 3>& q) {
  for (const auto* t : {&p, &q}) {
    for (int e = 0; e < 3; ++e) {
      const Vec2 a = (*t)[e], b = (*t)[(e + 1) % 3];
      const Vec2 n{b.y - a.y, a.x - b.x};
      double pmin = INFINITY, pmax = -INFINITY, qmin = INFINITY, qmax = -INFINITY;
      for (int v = 0; v < 3; ++v) {
        pmin = std::min(pmin, dot(n, p[v]));
        pmax = std::max(pmax, dot(n, p[v]));
        qmin = std::min(qmin, dot(n, q[v]));
        qmax = std::max(qmax, dot(n, q[v]));
      }
      if (pmax < qmin || qmax < pmin) return false;
    }
  }
  return true;
}

// The Verlet property: after every node has moved by less than margin/2, every pair of contact
// triangles that overlap is still in the list built before the move.
TEST(ContactBroadPhase, ListStaysCompleteWithinHalfTheSkin) {
  const double skin = 0.1e-3;
  std::size_t checked = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Mesh mesh = disk_packing(seed);
    const ContactTriangles ct = build_contact_triangles(mesh);
    BroadPhase bp;
    std::vector<CandidatePair> pairs;
    bp.find_pairs(ct, mesh.x0.data(), mesh.y0.data(), skin, pairs);
    std::sort(pairs.begin(), pairs.end());
    Rng rng(seed + 1000);
    std::vector<double> x = mesh.x0, y = mesh.y0;
    for (Index v = 0; v < mesh.node_count(); ++v) {
      const double r = 0.4999 * skin * std::sqrt(rng.uniform()), a = rng.uniform(0.0, 2.0 * std::numbers::pi);
      x[v] += r * std::cos(a);
      y[v] += r * std::sin(a);
    }
    auto corners = [&](Index i) {
      const Tri3& t = ct.nodes[i];
      return std::array<Vec2, 3>{Vec2{x[t[0]], y[t[0]]}, Vec2{x[t[1]], y[t[1]]}, Vec2{x[t[2]], y[t[2]]}};
    };
    for (const CandidatePair& p : all_pairs_search(ct, x.data(), y.data(), skin)) {
      if (!triangles_overlap(corners(p.first), corners(p.second))) continue;
      ASSERT_TRUE(std::binary_search(pairs.begin(), pairs.end(), p)) << "seed " << seed;
      ++checked;
    }
  }
  EXPECT_GT(checked, 100u);
}

TEST(ContactBroadPhase, RejectsNegativeMargin) {
  const Mesh mesh = disk_packing(1);
  const ContactTriangles ct = build_contact_triangles(mesh);
  BroadPhase bp;
  std::vector<CandidatePair> pairs;
  EXPECT_THROW(bp.find_pairs(ct, mesh.x0.data(), mesh.y0.data(), -1.0, pairs), Error);
}

}  // namespace
