// A parallel sum whose bits depend only on the number of threads: the terms are split among the
// OpenMP threads by a static schedule, and the threads' partial sums are added in thread order.
// (An OpenMP reduction adds the partials in the order in which the threads finish, so that a sum
// accumulated over several parallel loops can differ in its last bit from one run to the next.)
// For the recorded diagnostics (strain and kinetic energies), computed at sample steps only.
#pragma once

#include <omp.h>

#include <cstddef>
#include <vector>

namespace gouge {

// The sum of term(i) for i in [begin, end).
template <class Index, class Term>
double ordered_sum(Index begin, Index end, Term term) {
  constexpr std::size_t stride = 8;  // one cache line per thread
  const int threads = omp_get_max_threads();
  std::vector<double> partial(static_cast<std::size_t>(threads) * stride, 0.0);
#pragma omp parallel
  {
    double sum = 0.0;
#pragma omp for schedule(static)
    for (Index i = begin; i < end; ++i) sum += term(i);
    partial[static_cast<std::size_t>(omp_get_thread_num()) * stride] = sum;
  }
  double total = 0.0;
  for (int t = 0; t < threads; ++t) total += partial[static_cast<std::size_t>(t) * stride];
  return total;
}

}  // namespace gouge
