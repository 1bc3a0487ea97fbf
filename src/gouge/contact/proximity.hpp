// Distances between points, segments and triangles in 2D, for the role filter of the candidate
// pairs: a target point can only enter a contactor triangle if it came within the skin of the
// triangle when the pairs were built (before the next build the nodes of the two bodies move by at
// most m_a + m_b <= skin; the point, a convex combination of its edge's two nodes, and any point of
// the triangle, one of the triangle's three, move at most m_a and m_b, so they close in by at most
// the skin). Squared distances, in the units of the coordinates.
#pragma once

#include <algorithm>
#include <array>

#include "gouge/core/vec2.hpp"

namespace gouge {

// Squared distance from p to the segment [a, b].
inline double point_segment_distance2(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a, ap = p - a;
  const double len2 = dot(ab, ab);
  const double t = len2 > 0.0 ? std::clamp(dot(ap, ab) / len2, 0.0, 1.0) : 0.0;
  const Vec2 d = ap - t * ab;
  return dot(d, d);
}

// True if the closed segments [a, b] and [c, d] meet.
inline bool segments_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  return (d1 == 0 && point_segment_distance2(c, a, b) == 0) ||
         (d2 == 0 && point_segment_distance2(d, a, b) == 0) ||
         (d3 == 0 && point_segment_distance2(a, c, d) == 0) ||
         (d4 == 0 && point_segment_distance2(b, c, d) == 0);
}

// Squared distance between the segments [a, b] and [c, d].
inline double segment_segment_distance2(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  if (segments_intersect(a, b, c, d)) return 0.0;
  return std::min({point_segment_distance2(a, c, d), point_segment_distance2(b, c, d),
                   point_segment_distance2(c, a, b), point_segment_distance2(d, a, b)});
}

// True if p lies in the closed triangle t (either orientation).
inline bool point_in_triangle(Vec2 p, const std::array<Vec2, 3>& t) {
  const double c0 = cross(t[1] - t[0], p - t[0]), c1 = cross(t[2] - t[1], p - t[1]),
               c2 = cross(t[0] - t[2], p - t[2]);
  return (c0 >= 0 && c1 >= 0 && c2 >= 0) || (c0 <= 0 && c1 <= 0 && c2 <= 0);
}

// Squared distance from p to the (filled) triangle t: zero inside.
inline double point_triangle_distance2(Vec2 p, const std::array<Vec2, 3>& t) {
  if (point_in_triangle(p, t)) return 0.0;
  return std::min({point_segment_distance2(p, t[0], t[1]), point_segment_distance2(p, t[1], t[2]),
                   point_segment_distance2(p, t[2], t[0])});
}

// Lower bound on the distance from a triangle of a point with barycentric coordinates
// (l0, l1, l2) in it, given the lengths of their gradients, g_i = |grad lambda_i| = 1 / h_i (h_i:
// the triangle's height over the edge opposite vertex i). lambda_i / g_i is the signed distance
// from the line of that edge, positive on the triangle's side, so a point outside the edge's
// half-plane is at least -lambda_i / g_i from the triangle; the bound is exact where the nearest
// point of the triangle is inside an edge. Not positive for a point in the triangle. For the
// narrow phase: a target point this far from a contactor cannot enter it before the two have
// closed in by that much.
inline double barycentric_distance_bound(double l0, double l1, double l2, double g0, double g1, double g2) {
  return std::max({-l0 / g0, -l1 / g1, -l2 / g2});
}

// Squared distance between the segment [a, b] and the (filled) triangle t: zero if they meet.
inline double segment_triangle_distance2(Vec2 a, Vec2 b, const std::array<Vec2, 3>& t) {
  if (point_in_triangle(a, t) || point_in_triangle(b, t)) return 0.0;
  return std::min({segment_segment_distance2(a, b, t[0], t[1]), segment_segment_distance2(a, b, t[1], t[2]),
                   segment_segment_distance2(a, b, t[2], t[0])});
}

}  // namespace gouge
