// Broad phase of contact detection (PHYSICS.md 5.2): the candidate pairs of contact triangles.
//
// Each contact triangle is bounded by the circle about its centroid through its farthest vertex.
// A pair (i, j) is a candidate when the triangles belong to different bodies, share no node, and
// |c_i - c_j| < r_i + r_j + margin. With margin = the Verlet skin, the list stays complete while the
// nodes of any two bodies have moved by at most m_a + m_b <= margin from where they were at the
// build: every vertex of a triangle of body a then lies within r + m_a of its old centre, so two
// triangles that were farther apart cannot overlap (every node within margin/2 is a special case).
//
// Search: a cell sort with no linked lists. Triangles are split into size classes (class 0: radius
// up to 2 x the median radius; class k: up to 2^(k+1) x the median), so that a few large triangles
// (coarse plate elements) do not inflate the cells of the many small ones. Each class is binned in
// a grid of cell size 2 max(r) + margin by a counting sort into one flat array: over the cells of
// the class's bounding box in order along its longer side when there are at most 4 cells per
// triangle (then the sweep runs through space in order and stays in cache), else over hashed cells (memory
// linear in the number of triangles, whatever the extent of the domain). Within a class,
// every cell is swept against itself and its 4 forward neighbours, so each pair is visited once;
// a triangle of a smaller class queries the cells of every larger class round its circle. Cost:
// linear in the number of contact triangles for triangles of similar size per class. The sweeps
// run in parallel (OpenMP); the pair list is the same for any number of threads.
#pragma once

#include <cstdint>
#include <vector>

#include "gouge/contact/contact_triangles.hpp"
#include "gouge/core/per_thread.hpp"

namespace gouge {

// Two contact-triangle indices, first < second.
struct CandidatePair {
  Index first = 0, second = 0;
  friend bool operator==(const CandidatePair&, const CandidatePair&) = default;
  friend auto operator<=>(const CandidatePair&, const CandidatePair&) = default;
};

// Bounding circles of the contact triangles at the given node positions.
struct BoundingCircles {
  std::vector<double> cx, cy, r;
};
void compute_bounding_circles(const ContactTriangles& ct, const double* x, const double* y,
                              BoundingCircles& out);

// True if triangles i and j of `ct` may interact: different bodies and no shared node.
inline bool may_interact(const ContactTriangles& ct, Index i, Index j) {
  if (ct.body[i] == ct.body[j]) return false;
  const Tri3& a = ct.nodes[i];
  const Tri3& b = ct.nodes[j];
  for (Index u : a) {
    if (u == b[0] || u == b[1] || u == b[2]) return false;
  }
  return true;
}

class BroadPhase {
 public:
  // Replaces `pairs` with every candidate pair (see above). The order is deterministic and does not
  // depend on the number of threads. Throws gouge::Error if margin is negative or not finite.
  void find_pairs(const ContactTriangles& ct, const double* x, const double* y, double margin,
                  std::vector<CandidatePair>& pairs);

  // Number of size classes of the last search.
  int class_count() const { return static_cast<int>(levels_.size()); }

 private:
  struct Level {
    double cell = 0.0;                        // cell size, m
    double r_max = 0.0;                       // largest bounding radius in the class
    std::vector<Index> items;                 // contact triangles of the class, in index order
    std::vector<std::int32_t> ix, iy;         // cell of each item (parallel to items)
    std::vector<std::uint32_t> bucket_start;  // counting-sort offsets, buckets + 1
    std::vector<Index> sorted;                // positions into items, sorted by bucket (stable)
    std::vector<double> sx, sy, sr;           // circles in sorted order (contiguous sweeps)
    std::uint32_t mask = 0;                   // hashed grid: buckets - 1 (a power of two)
    std::int32_t nx = 0, ny = 0;              // dense grid: cells per row and rows (0: hashed)
    std::uint32_t bucket(std::int32_t cx, std::int32_t cy) const;
  };
  void bin(Level& level, double ox, double oy);
  template <typename F>
  void for_each_in_cell(const Level& level, std::int32_t cx, std::int32_t cy, F&& f) const;

  BoundingCircles circles_;
  std::vector<Level> levels_;
  std::vector<PerThread<CandidatePair>> thread_pairs_;  // per thread (core/per_thread.hpp)
};

// Reference search for tests: every pair tested against every other, O(N^2). Sorted.
std::vector<CandidatePair> all_pairs_search(const ContactTriangles& ct, const double* x, const double* y,
                                            double margin);

}  // namespace gouge
