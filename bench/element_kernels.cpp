// Throughput of the element force kernels: 3-node (CST) and 6-node composite triangles, 80,000
// elements each, at 1 and 2 OpenMP threads. Prints element-steps/s (one "step" = all element forces
// of the mesh once). Run: build/release/bench/element_kernels
#include <benchmark/benchmark.h>
#include <omp.h>

#include "gouge/core/rng.hpp"
#include "gouge/mesh/generators.hpp"
#include "gouge/solver/model.hpp"
#include "gouge/solver/state.hpp"

namespace {

using namespace gouge;

struct Fixture {
  Model model;
  State state;
  std::vector<double> fx, fy;

  explicit Fixture(bool composite) {
    Material m;
    m.name = "grain";
    m.density = 1150.0;
    m.youngs_modulus = 0.4e9;
    m.poisson_ratio = 0.4;
    model.materials.push_back(m);
    // 200 x 200 cells: 80,000 3-node triangles; 200 x 200 composite triangles: 80,000 elements.
    model.mesh.add_body("block", BodyKind::block, 0,
                        composite ? rectangle_tri6(0.2, 0.2, 200, 200) : rectangle_tri3(0.2, 0.2, 200, 200));
    model.prepare();
    state = State::at_rest(model);
    Rng rng(1);
    for (std::size_t i = 0; i < state.x.size(); ++i) {
      state.x[i] += 1e-6 * rng.uniform(-1.0, 1.0);
      state.y[i] += 1e-6 * rng.uniform(-1.0, 1.0);
    }
    fx.assign(state.x.size(), 0.0);
    fy.assign(state.x.size(), 0.0);
  }
  NodeView view() {
    return {state.x.data(), state.y.data(), state.vx.data(), state.vy.data(), fx.data(), fy.data()};
  }
};

void BM_cst(benchmark::State& bs) {
  static Fixture f(false);
  omp_set_num_threads(static_cast<int>(bs.range(0)));
  const NodeView v = f.view();
  for (auto _ : bs) {
    benchmark::DoNotOptimize(add_cst_forces(f.model.cst, f.model.laws, f.model.thickness, v));
    benchmark::ClobberMemory();
  }
  bs.counters["elements"] = static_cast<double>(f.model.cst.size());
  bs.counters["element_steps_per_s"] = benchmark::Counter(static_cast<double>(f.model.cst.size()),
                                                          benchmark::Counter::kIsIterationInvariantRate);
}

void BM_composite(benchmark::State& bs) {
  static Fixture f(true);
  omp_set_num_threads(static_cast<int>(bs.range(0)));
  const NodeView v = f.view();
  for (auto _ : bs) {
    benchmark::DoNotOptimize(add_composite_forces(f.model.composite, f.model.laws, f.model.thickness, v));
    benchmark::ClobberMemory();
  }
  bs.counters["elements"] = static_cast<double>(f.model.composite.size());
  bs.counters["element_steps_per_s"] = benchmark::Counter(static_cast<double>(f.model.composite.size()),
                                                          benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

BENCHMARK(BM_cst)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_composite)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
