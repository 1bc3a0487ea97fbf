// Tests of the distances of contact/proximity.hpp (the role filter of the candidate pairs) against
// brute-force sampling of the segment and the filled triangle.
#include <gtest/gtest.h>

#include <cmath>

#include "gouge/contact/proximity.hpp"
#include "gouge/core/rng.hpp"

namespace {

using namespace gouge;

// Smallest distance between points sampled densely on the segment and in the triangle.
double sampled_distance(Vec2 a, Vec2 b, const std::array<Vec2, 3>& t) {
  double best = INFINITY;
  const int n = 60;
  for (int i = 0; i <= n; ++i) {
    const Vec2 p = a + (static_cast<double>(i) / n) * (b - a);
    for (int j = 0; j <= n; ++j) {
      for (int k = 0; j + k <= n; ++k) {
        const double u = static_cast<double>(j) / n, v = static_cast<double>(k) / n;
        const Vec2 q = t[0] + u * (t[1] - t[0]) + v * (t[2] - t[0]);
        best = std::min(best, norm(p - q));
      }
    }
  }
  return best;
}

TEST(ContactProximity, SegmentTriangleDistanceMatchesSampling) {
  Rng rng(5);
  int touching = 0;
  for (int trial = 0; trial < 300; ++trial) {
    auto point = [&] { return Vec2{rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)}; };
    const std::array<Vec2, 3> t{point(), point(), point()};
    const Vec2 a = point(), b = point();
    const double exact = std::sqrt(segment_triangle_distance2(a, b, t));
    const double sampled = sampled_distance(a, b, t);
    // Sampling overestimates by at most the sample spacing (about 2/60 of the sizes here).
    EXPECT_LE(exact, sampled + 1e-12) << "trial " << trial;
    EXPECT_GE(exact, sampled - 0.08) << "trial " << trial;
    touching += exact == 0.0;
  }
  EXPECT_GT(touching, 30);  // crossing and contained segments were exercised
}

TEST(ContactProximity, PointTriangleDistanceMatchesSampling) {
  Rng rng(7);
  int inside = 0;
  for (int trial = 0; trial < 300; ++trial) {
    auto point = [&] { return Vec2{rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)}; };
    const std::array<Vec2, 3> t{point(), point(), point()};
    const Vec2 p = point();
    const double exact = std::sqrt(point_triangle_distance2(p, t));
    const double sampled = sampled_distance(p, p, t);
    EXPECT_LE(exact, sampled + 1e-12) << "trial " << trial;
    EXPECT_GE(exact, sampled - 0.08) << "trial " << trial;
    inside += exact == 0.0;
  }
  EXPECT_GT(inside, 10);
}

// The narrow phase's bound from barycentric coordinates, with the frame G^-1 it computes them by.
TEST(ContactProximity, BarycentricBoundIsBelowTheDistance) {
  Rng rng(11);
  int exact_cases = 0, vertex_cases = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    auto point = [&] { return Vec2{rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)}; };
    const std::array<Vec2, 3> t{point(), point(), point()};
    const double g11 = t[1].x - t[0].x, g12 = t[2].x - t[0].x, g21 = t[1].y - t[0].y, g22 = t[2].y - t[0].y;
    const double det = g11 * g22 - g12 * g21;
    if (std::fabs(det) < 1e-3) continue;
    const double a = g22 / det, b = -g12 / det, c = -g21 / det, d = g11 / det;
    const double grad1 = std::hypot(a, b), grad2 = std::hypot(c, d), grad0 = std::hypot(a + c, b + d);
    const Vec2 p{rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0)};
    const double l1 = a * (p.x - t[0].x) + b * (p.y - t[0].y), l2 = c * (p.x - t[0].x) + d * (p.y - t[0].y);
    const double l0 = 1.0 - l1 - l2;
    const double bound = barycentric_distance_bound(l0, l1, l2, grad0, grad1, grad2);
    const double exact = std::sqrt(point_triangle_distance2(p, t));
    if (exact == 0.0) {
      EXPECT_LE(bound, 1e-12) << trial;  // inside: not positive
      continue;
    }
    EXPECT_GT(bound, 0.0) << trial;
    EXPECT_LE(bound, exact * (1.0 + 1e-12)) << trial;
    // Exact where the nearest point of the triangle is inside an edge (the term of that edge is
    // the distance itself); strictly below where it is a vertex.
    const double vertex = std::min({norm(p - t[0]), norm(p - t[1]), norm(p - t[2])});
    if (vertex > exact * (1.0 + 1e-9)) {
      EXPECT_NEAR(bound, exact, 1e-12 * exact) << trial;
      ++exact_cases;
    } else {
      EXPECT_LT(bound, exact) << trial;
      ++vertex_cases;
    }
  }
  EXPECT_GT(exact_cases, 200);
  EXPECT_GT(vertex_cases, 200);
}

TEST(ContactProximity, SimpleCases) {
  const std::array<Vec2, 3> t{Vec2{0, 0}, Vec2{1, 0}, Vec2{0, 1}};
  EXPECT_DOUBLE_EQ(segment_triangle_distance2({0.1, 0.1}, {0.2, 0.2}, t), 0.0);  // inside
  EXPECT_DOUBLE_EQ(segment_triangle_distance2({-1, 0.5}, {2, 0.5}, t), 0.0);     // crossing
  EXPECT_DOUBLE_EQ(segment_triangle_distance2({0, -2}, {1, -2}, t), 4.0);        // parallel below
  EXPECT_NEAR(segment_triangle_distance2({1, 1}, {2, 2}, t), 0.5, 1e-15);        // off the hypotenuse
  EXPECT_DOUBLE_EQ(point_segment_distance2({2, 0}, {0, 0}, {1, 0}), 1.0);
  EXPECT_DOUBLE_EQ(point_triangle_distance2({0.2, 0.2}, t), 0.0);  // inside
  EXPECT_DOUBLE_EQ(point_triangle_distance2({0.5, -3}, t), 9.0);   // below the base
  EXPECT_NEAR(point_triangle_distance2({1, 1}, t), 0.5, 1e-15);    // off the hypotenuse
  EXPECT_TRUE(segments_intersect({0, 0}, {1, 1}, {0, 1}, {1, 0}));
  EXPECT_FALSE(segments_intersect({0, 0}, {1, 0}, {0, 1}, {1, 1}));
}

}  // namespace
