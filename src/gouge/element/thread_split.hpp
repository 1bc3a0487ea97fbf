// The work of a step split among the threads by slabs of space (docs/performance.md, "Where the
// second thread's time goes"). With two cores on separate caches, a line of positions or
// velocities that one core read in a step and the other then writes costs the writer about ten
// times the line's arithmetic (bench/thread_memory): the integration ran at a fraction of its speed
// over the nodes that both threads' kernels had read. With the grains numbered row by row, the
// seam between the threads' contiguous node ranges is a horizontal line the length of the fault
// (two rows of grains read by both). Splitting every phase by the same vertical slabs of x leaves
// only the slabs' borders shared: each node belongs to the thread of its slab, each element and
// each contact target to the thread of its nodes, and every loop of a step (element kernels,
// gathers, contact parts, integration) gives each thread the items of its slab. It pays only where
// each thread's nodes are a few contiguous ranges (the grains numbered column by column): the
// hardware prefetchers read past the end of every range into the other thread's lines. Only the
// assignment of work to threads changes: every sum is formed in the same order as with the static
// splits, so results are bitwise the same.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "gouge/mesh/mesh.hpp"

namespace gouge {

// omp_get_num_threads() and omp_get_thread_num() (for the templates here without omp.h).
std::size_t team_size();
std::size_t team_member();

// Runs [begin, end) of consecutive item indices given to each of `threads` threads.
struct ThreadRuns {
  int threads = 0;  // 0: no split (the loops share their items statically)
  std::vector<std::vector<std::array<std::size_t, 2>>> runs;  // per thread, ascending
  // Inside a parallel region: whether this split applies to its team (one of `threads` threads).
  bool applies() const;
  // This thread's runs (call only where applies()).
  const std::vector<std::array<std::size_t, 2>>& mine() const;
};

// Calls f(b, e) for the ranges [b, e) of this thread's share of the items [begin, end): inside a
// team where `split` applies, its runs (run [r0, r1) covering the items [per r0, per r1));
// otherwise an equal contiguous share (the whole range outside a parallel region). No barrier.
template <class F>
void for_my_ranges(const ThreadRuns* split, std::size_t per, std::size_t begin, std::size_t end, F&& f) {
  if (split != nullptr && split->applies()) {
    for (const auto& run : split->mine()) {
      const std::size_t b = std::max(begin, run[0] * per), e = std::min(end, run[1] * per);
      if (b < e) f(b, e);
    }
    return;
  }
  const std::size_t team = team_size(), me = team_member(), n = end > begin ? end - begin : 0;
  const std::size_t b = begin + n * me / team, e = begin + n * (me + 1) / team;
  if (b < e) f(b, e);
}

// The same, item by item: f(i).
template <class F>
void for_my_items(const ThreadRuns* split, std::size_t per, std::size_t begin, std::size_t end, F&& f) {
  for_my_ranges(split, per, begin, end, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) f(i);
  });
}

// The runs of `owner` (owner[i] < threads: the thread of item i).
ThreadRuns runs_by_owner(std::span<const std::uint8_t> owner, int threads);

// The thread of each node: the slab of x it lies in, `threads` slabs of equal node counts (the
// x quantiles of the nodes); ties of x go to the lower slab.
std::vector<std::uint8_t> node_slabs(std::span<const double> x, int threads);

// The thread that owns most of `nodes` (the lowest among equals).
std::uint8_t majority_owner(std::span<const Index> nodes, std::span<const std::uint8_t> node_owner,
                            int threads);

}  // namespace gouge
