// What a host's cores charge for sharing memory (issue 6, docs/performance.md, "Where the second
// thread's time goes"): the integration's loop over the nodes (read f, 1/m, v, x; write v, x) on
// two threads, each on its own half, after the other thread has read or written a share of this
// half's lines, and with each thread's nodes in interleaved chunks; and what an OpenMP parallel
// region and a barrier cost. On the 2026-12-22 host (2 vCPUs on separate caches) a line that the
// other core had read cost this core's write about ten times the line's arithmetic, which is why
// the step's splits keep each thread's nodes contiguous and its seam with the other short.
//
//   build/release/bench/thread_memory [--nodes=88861] [--reps=1000]
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

using clock_type = std::chrono::steady_clock;

volatile double kept = 0.0;  // where the timed reads' sums go, so that they are not optimised away

struct Nodes {
  std::vector<double> fx, fy, inv, vx, vy, x, y;
  explicit Nodes(std::size_t n)
      : fx(n, 1e-9), fy(n, -1e-9), inv(n, 1.0), vx(n, 0.0), vy(n, 0.0), x(n, 0.0), y(n, 0.0) {}
  std::size_t size() const { return x.size(); }
};

// The free update of Stepper::step on nodes [lo, hi).
void integrate(Nodes& d, std::size_t lo, std::size_t hi) {
  const double dt = 1e-7;
  double* vx = d.vx.data();
  double* vy = d.vy.data();
  double* x = d.x.data();
  double* y = d.y.data();
  const double* fx = d.fx.data();
  const double* fy = d.fy.data();
  const double* inv = d.inv.data();
#pragma omp simd
  for (std::size_t i = lo; i < hi; ++i) {
    const double a = vx[i] + dt * fx[i] * inv[i], b = vy[i] + dt * fy[i] * inv[i];
    vx[i] = a;
    vy[i] = b;
    x[i] += dt * a;
    y[i] += dt * b;
  }
}

enum class Touch { none, read_positions, write_forces };

// ms per pass of the integration on two threads (halves), each pass after the other thread has
// touched `share` of this thread's half (one access per 64-byte line).
double shared_pass(Nodes& d, int reps, Touch touch, double share) {
  const std::size_t n = d.size();
  double seconds = 0.0, sink = 0.0;
  for (int r = 0; r < reps; ++r) {
#pragma omp parallel num_threads(2) reduction(+ : sink)
    {
      const std::size_t other = 1 - static_cast<std::size_t>(omp_get_thread_num());
      const std::size_t lo = n * other / 2;
      const std::size_t hi = lo + static_cast<std::size_t>(share * static_cast<double>(n / 2));
      for (std::size_t i = lo; i < hi; i += 8) {
        if (touch == Touch::read_positions) sink += d.x[i] + d.y[i] + d.vx[i] + d.vy[i];
        if (touch == Touch::write_forces) {
          d.fx[i] += 1e-30;
          d.fy[i] -= 1e-30;
        }
      }
    }
    const auto t0 = clock_type::now();
#pragma omp parallel num_threads(2)
    {
      const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
      integrate(d, n * t / 2, n * (t + 1) / 2);
    }
    seconds += std::chrono::duration<double>(clock_type::now() - t0).count();
  }
  kept = kept + sink;  // the reads are not optimised away
  return 1e3 * seconds / reps;
}

// ms per pass with each of two threads' nodes in alternating chunks of `chunk` nodes.
double chunked_pass(Nodes& d, int reps, std::size_t chunk) {
  const std::size_t n = d.size();
  const auto t0 = clock_type::now();
  for (int r = 0; r < reps; ++r) {
#pragma omp parallel num_threads(2)
    {
      const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
      for (std::size_t c = t * chunk; c < n; c += 2 * chunk) integrate(d, c, std::min(n, c + chunk));
    }
  }
  return 1e3 * std::chrono::duration<double>(clock_type::now() - t0).count() / reps;
}

double one_thread_pass(Nodes& d, int reps) {
  const auto t0 = clock_type::now();
  for (int r = 0; r < reps; ++r) integrate(d, 0, d.size());
  return 1e3 * std::chrono::duration<double>(clock_type::now() - t0).count() / reps;
}

long option(int argc, char** argv, const char* name, long fallback, long lo, long hi) {
  const std::string key = std::string("--") + name + "=";
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], key.c_str(), key.size()) != 0) continue;
    char* end = nullptr;
    const long v = std::strtol(argv[i] + key.size(), &end, 10);
    if (*end != '\0' || v < lo || v > hi) {
      std::fprintf(stderr, "thread_memory: %s = '%s': a whole number from %ld to %ld\n", name,
                   argv[i] + key.size(), lo, hi);
      std::exit(2);
    }
    return v;
  }
  return fallback;
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--nodes=", 8) != 0 && std::strncmp(argv[i], "--reps=", 7) != 0) {
      std::fprintf(stderr, "usage: thread_memory [--nodes=N (88861)] [--reps=R (1000)]\n");
      return 2;
    }
  }
  const std::size_t n = static_cast<std::size_t>(option(argc, argv, "nodes", 88861, 1024, 100000000));
  const int reps = static_cast<int>(option(argc, argv, "reps", 1000, 10, 10000000));
  Nodes d(n);
  std::printf("integration loop over %zu nodes (88 bytes each per pass), %d passes per figure\n", n, reps);
  one_thread_pass(d, reps / 10 + 1);  // warm-up
  const double one = one_thread_pass(d, reps);
  std::printf("  1 thread                                        %8.4f ms/pass  %6.1f GB/s\n", one,
              88e-6 * static_cast<double>(n) / one);
  const double base = shared_pass(d, reps, Touch::none, 0.0);
  std::printf("  2 threads, halves                               %8.4f ms/pass  %6.1f GB/s\n", base,
              88e-6 * static_cast<double>(n) / base);
  for (double share : {0.1, 0.25, 1.0}) {
    const double t = shared_pass(d, reps, Touch::read_positions, share);
    const double lines = 4.0 * share * static_cast<double>(n) / 8.0;  // x, y, vx, vy of the other's share
    std::printf(
        "  2 threads, other read %3.0f %% of my x, y, v     %8.4f ms/pass  (+%.1f ns per line read)\n",
        100 * share, t, 1e6 * (t - base) / lines);
  }
  const double wf = shared_pass(d, reps, Touch::write_forces, 1.0);
  std::printf("  2 threads, other wrote all my f                 %8.4f ms/pass\n", wf);
  for (std::size_t chunk : {n / 2, std::size_t{3000}, std::size_t{512}, std::size_t{64}}) {
    std::printf("  2 threads, chunks of %7zu nodes in turn       %8.4f ms/pass\n", chunk,
                chunked_pass(d, reps, chunk));
  }
  // Fork and join of an empty region, and a barrier, on 2 threads.
  const int regions = 20 * reps;
  double sink = 0.0;
  auto t0 = clock_type::now();
  for (int r = 0; r < regions; ++r) {
#pragma omp parallel num_threads(2) reduction(+ : sink)
    sink += 1.0;
  }
  const double region_us = 1e6 * std::chrono::duration<double>(clock_type::now() - t0).count() / regions;
  t0 = clock_type::now();
#pragma omp parallel num_threads(2)
  for (int r = 0; r < regions; ++r) {
#pragma omp barrier
  }
  const double barrier_us = 1e6 * std::chrono::duration<double>(clock_type::now() - t0).count() / regions;
  kept = kept + sink;
  std::printf("OpenMP on 2 threads: an empty parallel region %.2f us, a barrier %.2f us\n", region_us,
              barrier_us);
  return 0;
}
