#include "gouge/contact/broad_phase.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "gouge/core/error.hpp"

namespace gouge {

namespace {

// Loops shorter than this run on one thread (a parallel region costs more than they do).
constexpr gouge::Index parallel_threshold = 2048;

inline std::uint32_t cell_hash(std::int32_t ix, std::int32_t iy) {
  std::uint32_t h =
      static_cast<std::uint32_t>(ix) * 0x9E3779B1u ^ static_cast<std::uint32_t>(iy) * 0x85EBCA77u;
  h ^= h >> 15;
  return h * 0x2C1B3C6Du;
}

inline std::int32_t cell_of(double v, double origin, double cell) {
  return static_cast<std::int32_t>(std::floor((v - origin) / cell));
}

// Concatenates the per-thread buffers in thread order (the order of a serial loop under
// schedule(static)).
void gather(std::vector<PerThread<CandidatePair>>& parts, std::vector<CandidatePair>& out) {
  for (auto& p : parts) {
    out.insert(out.end(), p.begin(), p.end());
    p.clear();
  }
}

}  // namespace

void compute_bounding_circles(const ContactTriangles& ct, const double* x, const double* y,
                              BoundingCircles& out) {
  const Index n = ct.size();
  out.cx.resize(n);
  out.cy.resize(n);
  out.r.resize(n);
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
  for (Index i = 0; i < n; ++i) {
    const Tri3& t = ct.nodes[i];
    const double cx = (x[t[0]] + x[t[1]] + x[t[2]]) / 3.0;
    const double cy = (y[t[0]] + y[t[1]] + y[t[2]]) / 3.0;
    double r2 = 0.0;
    for (Index v : t) {
      const double dx = x[v] - cx, dy = y[v] - cy;
      r2 = std::max(r2, dx * dx + dy * dy);
    }
    out.cx[i] = cx;
    out.cy[i] = cy;
    out.r[i] = std::sqrt(r2);
  }
}

std::uint32_t BroadPhase::Level::bucket(std::int32_t cx, std::int32_t cy) const {
  if (nx > 0) {
    if (cx < 0 || cy < 0 || cx >= nx || cy >= ny) return static_cast<std::uint32_t>(bucket_start.size() - 2);
    // The longer side is the slow index, so that neighbouring cells are close in the array.
    return nx >= ny ? static_cast<std::uint32_t>(cx) * static_cast<std::uint32_t>(ny) +
                          static_cast<std::uint32_t>(cy)
                    : static_cast<std::uint32_t>(cy) * static_cast<std::uint32_t>(nx) +
                          static_cast<std::uint32_t>(cx);
  }
  return cell_hash(cx, cy) & mask;
}

void BroadPhase::bin(Level& level, double ox, double oy) {
  const std::size_t n = level.items.size();
  level.ix.resize(n);
  level.iy.resize(n);
  std::int32_t max_x = 0, max_y = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const Index i = level.items[k];
    level.ix[k] = cell_of(circles_.cx[i], ox, level.cell);
    level.iy[k] = cell_of(circles_.cy[i], oy, level.cell);
    max_x = std::max(max_x, level.ix[k]);
    max_y = std::max(max_y, level.iy[k]);
  }
  // Dense row-order grid if it is small enough, else hashed cells.
  std::uint64_t buckets = (static_cast<std::uint64_t>(max_x) + 1) * (static_cast<std::uint64_t>(max_y) + 1);
  if (buckets <= 4 * static_cast<std::uint64_t>(n) + 64) {
    level.nx = max_x + 1;
    level.ny = max_y + 1;
  } else {
    level.nx = level.ny = 0;
    buckets = 16;
    while (buckets < 2 * n) buckets <<= 1;
    level.mask = static_cast<std::uint32_t>(buckets - 1);
  }
  // One extra, always empty, bucket answers the cells outside a dense grid.
  level.bucket_start.assign(buckets + 2, 0);
  std::vector<std::uint32_t> key(n);
  for (std::size_t k = 0; k < n; ++k) {
    key[k] = level.bucket(level.ix[k], level.iy[k]);
    ++level.bucket_start[key[k] + 1];
  }
  for (std::uint64_t b = 0; b + 1 < level.bucket_start.size(); ++b)
    level.bucket_start[b + 1] += level.bucket_start[b];
  level.sorted.resize(n);
  std::vector<std::uint32_t> fill(level.bucket_start.begin(), level.bucket_start.end() - 1);
  for (std::size_t k = 0; k < n; ++k) level.sorted[fill[key[k]]++] = static_cast<Index>(k);
  level.sx.resize(n);
  level.sy.resize(n);
  level.sr.resize(n);
  for (std::size_t q = 0; q < n; ++q) {
    const Index i = level.items[level.sorted[q]];
    level.sx[q] = circles_.cx[i];
    level.sy[q] = circles_.cy[i];
    level.sr[q] = circles_.r[i];
  }
}

template <typename F>
void BroadPhase::for_each_in_cell(const Level& level, std::int32_t cx, std::int32_t cy, F&& f) const {
  const std::uint32_t b = level.bucket(cx, cy);
  if (level.nx > 0) {
    for (std::uint32_t q = level.bucket_start[b]; q < level.bucket_start[b + 1]; ++q) f(level.sorted[q], q);
    return;
  }
  for (std::uint32_t q = level.bucket_start[b]; q < level.bucket_start[b + 1]; ++q) {
    const Index k = level.sorted[q];
    if (level.ix[k] == cx && level.iy[k] == cy) f(k, q);
  }
}

void BroadPhase::find_pairs(const ContactTriangles& ct, const double* x, const double* y, double margin,
                            std::vector<CandidatePair>& pairs) {
  if (!(margin >= 0.0) || !std::isfinite(margin)) fail("broad phase: margin = {} m: must be >= 0", margin);
  pairs.clear();
  const Index n = ct.size();
  levels_.clear();
  if (n < 2) return;
  compute_bounding_circles(ct, x, y, circles_);

  // Size classes relative to the median bounding radius.
  std::vector<double> radii(circles_.r);
  std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
  const double r_median = std::max(radii[radii.size() / 2], 1e-300);
  std::vector<std::uint8_t> level_of(n);
  int level_count = 1;
  double ox = INFINITY, oy = INFINITY;
  for (Index i = 0; i < n; ++i) {
    int l = 0;
    double limit = 2.0 * r_median;
    while (circles_.r[i] > limit && l < 40) {
      limit *= 2.0;
      ++l;
    }
    level_of[i] = static_cast<std::uint8_t>(l);
    level_count = std::max(level_count, l + 1);
    ox = std::min(ox, circles_.cx[i]);
    oy = std::min(oy, circles_.cy[i]);
  }
  if (!std::isfinite(ox) || !std::isfinite(oy)) fail("broad phase: a node position is not finite");
  levels_.resize(static_cast<std::size_t>(level_count));
  for (Index i = 0; i < n; ++i) {
    Level& level = levels_[level_of[i]];
    level.items.push_back(i);
    level.r_max = std::max(level.r_max, circles_.r[i]);
  }
  for (Level& level : levels_) {
    level.cell = std::max(2.0 * level.r_max + margin, 1e-300);
    if (!level.items.empty()) bin(level, ox, oy);
  }

  const int threads = omp_get_max_threads();
  thread_pairs_.resize(static_cast<std::size_t>(threads));
  const double* cx = circles_.cx.data();
  const double* cy = circles_.cy.data();
  const double* r = circles_.r.data();
  auto test = [&](Index i, Index j, std::vector<CandidatePair>& out) {
    const double dx = cx[i] - cx[j], dy = cy[i] - cy[j];
    const double reach = r[i] + r[j] + margin;
    if (dx * dx + dy * dy < reach * reach && may_interact(ct, i, j)) {
      out.push_back(i < j ? CandidatePair{i, j} : CandidatePair{j, i});
    }
  };

  // Pairs within each class: own cell (later positions only) and the 4 forward neighbours.
  static constexpr std::int32_t forward[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
  for (const Level& level : levels_) {
    const Index m = static_cast<Index>(level.items.size());
    if (m == 0) continue;
#pragma omp parallel if (m > parallel_threshold)
    {
      std::vector<CandidatePair>& out = thread_pairs_[static_cast<std::size_t>(omp_get_thread_num())];
#pragma omp for schedule(static)
      for (Index p = 0; p < m; ++p) {
        const Index k = level.sorted[p];
        const Index i = level.items[k];
        const std::int32_t ix = level.ix[k], iy = level.iy[k];
        const double px = level.sx[p], py = level.sy[p], pr = level.sr[p] + margin;
        // Circles in sorted order: the sweep reads them contiguously.
        auto near = [&](Index kj, std::uint32_t q) {
          const double dx = px - level.sx[q], dy = py - level.sy[q], reach = pr + level.sr[q];
          if (dx * dx + dy * dy < reach * reach) {
            const Index j = level.items[kj];
            if (may_interact(ct, i, j)) out.push_back(i < j ? CandidatePair{i, j} : CandidatePair{j, i});
          }
        };
        for_each_in_cell(level, ix, iy, [&](Index kj, std::uint32_t q) {
          if (q > p) near(kj, q);
        });
        for (const auto& d : forward) for_each_in_cell(level, ix + d[0], iy + d[1], near);
      }
    }
    gather(thread_pairs_, pairs);
  }

  // Pairs across classes: each triangle queries the grids of the larger classes.
  for (std::size_t a = 0; a + 1 < levels_.size(); ++a) {
    const Level& small = levels_[a];
    const Index m = static_cast<Index>(small.items.size());
    if (m == 0) continue;
#pragma omp parallel if (m > parallel_threshold)
    {
      std::vector<CandidatePair>& out = thread_pairs_[static_cast<std::size_t>(omp_get_thread_num())];
#pragma omp for schedule(static)
      for (Index k = 0; k < m; ++k) {
        const Index i = small.items[k];
        for (std::size_t b = a + 1; b < levels_.size(); ++b) {
          const Level& large = levels_[b];
          if (large.items.empty()) continue;
          const double reach = r[i] + large.r_max + margin;
          const std::int32_t x0 = cell_of(cx[i] - reach, ox, large.cell);
          const std::int32_t x1 = cell_of(cx[i] + reach, ox, large.cell);
          const std::int32_t y0 = cell_of(cy[i] - reach, oy, large.cell);
          const std::int32_t y1 = cell_of(cy[i] + reach, oy, large.cell);
          for (std::int32_t gy = y0; gy <= y1; ++gy) {
            for (std::int32_t gx = x0; gx <= x1; ++gx) {
              for_each_in_cell(large, gx, gy,
                               [&](Index kj, std::uint32_t) { test(i, large.items[kj], out); });
            }
          }
        }
      }
    }
    gather(thread_pairs_, pairs);
  }
}

std::vector<CandidatePair> all_pairs_search(const ContactTriangles& ct, const double* x, const double* y,
                                            double margin) {
  BoundingCircles c;
  compute_bounding_circles(ct, x, y, c);
  std::vector<CandidatePair> pairs;
  for (Index i = 0; i < ct.size(); ++i) {
    for (Index j = i + 1; j < ct.size(); ++j) {
      const double dx = c.cx[i] - c.cx[j], dy = c.cy[i] - c.cy[j];
      const double reach = c.r[i] + c.r[j] + margin;
      if (dx * dx + dy * dy < reach * reach && may_interact(ct, i, j)) pairs.push_back({i, j});
    }
  }
  return pairs;
}

}  // namespace gouge
