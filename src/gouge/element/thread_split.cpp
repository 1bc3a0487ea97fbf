#include "gouge/element/thread_split.hpp"

#include <omp.h>

#include <algorithm>

#include "gouge/core/error.hpp"

namespace gouge {

std::size_t team_size() {
  return static_cast<std::size_t>(omp_get_num_threads());
}
std::size_t team_member() {
  return static_cast<std::size_t>(omp_get_thread_num());
}

bool ThreadRuns::applies() const {
  return threads > 1 && omp_get_num_threads() == threads;
}

const std::vector<std::array<std::size_t, 2>>& ThreadRuns::mine() const {
  return runs[static_cast<std::size_t>(omp_get_thread_num())];
}

ThreadRuns runs_by_owner(std::span<const std::uint8_t> owner, int threads) {
  if (threads < 1 || threads > 255) fail("thread split: {} threads (1 to 255 allowed)", threads);
  ThreadRuns r;
  r.threads = threads;
  r.runs.resize(static_cast<std::size_t>(threads));
  std::size_t begin = 0;
  for (std::size_t i = 1; i <= owner.size(); ++i) {
    if (i < owner.size() && owner[i] == owner[begin]) continue;
    const std::uint8_t t = owner[begin];
    if (t >= threads) fail("thread split: item {} has thread {} of {}", begin, t, threads);
    auto& mine = r.runs[t];
    if (!mine.empty() && mine.back()[1] == begin) {
      mine.back()[1] = i;
    } else {
      mine.push_back({begin, i});
    }
    begin = i;
  }
  return r;
}

std::vector<std::uint8_t> node_slabs(std::span<const double> x, int threads) {
  if (threads < 1 || threads > 255) fail("thread split: {} threads (1 to 255 allowed)", threads);
  std::vector<std::uint8_t> slab(x.size(), 0);
  if (threads == 1 || x.empty()) return slab;
  std::vector<double> sorted(x.begin(), x.end());
  std::sort(sorted.begin(), sorted.end());
  std::vector<double> bound(static_cast<std::size_t>(threads - 1));
  for (int t = 1; t < threads; ++t) {
    bound[static_cast<std::size_t>(t - 1)] =
        sorted[std::min(sorted.size() - 1, sorted.size() * static_cast<std::size_t>(t) / threads)];
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    slab[i] = static_cast<std::uint8_t>(std::lower_bound(bound.begin(), bound.end(), x[i]) - bound.begin());
  }
  return slab;
}

std::uint8_t majority_owner(std::span<const Index> nodes, std::span<const std::uint8_t> node_owner,
                            int threads) {
  std::array<std::size_t, 256> count{};
  for (Index v : nodes) ++count[node_owner[v]];
  const auto end = count.begin() + threads;
  return static_cast<std::uint8_t>(std::max_element(count.begin(), end) - count.begin());
}

}  // namespace gouge
