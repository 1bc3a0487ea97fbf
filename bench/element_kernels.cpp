// Throughput of the element force kernels: 3-node (CST) and 6-node composite triangles, 80,000
// elements each, at 1 and 2 OpenMP threads. Prints element-steps/s (one "step" = all element forces
// of the mesh once). The 3-node kernel on one block, and on 3,334 grains of the paper (80,016
// elements), computed in grain blocks (cst_grains) and the general way (cst_grains_general: the
// same set without its grain blocks). Run: build/release/bench/element_kernels
#include <benchmark/benchmark.h>
#include <omp.h>

#include <string>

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

  enum Kind { block3, block6, grains };
  explicit Fixture(Kind kind) {
    Material m;
    m.name = "grain";
    m.density = 1150.0;
    m.youngs_modulus = 0.4e9;
    m.poisson_ratio = 0.4;
    model.materials.push_back(m);
    // 200 x 200 cells: 80,000 3-node triangles; 200 x 200 composite triangles: 80,000 elements;
    // or 3,334 grains of 24 triangles, 1.2 and 1.6 mm at random, on a 1.6 mm grid.
    if (kind == grains) {
      Rng pick(2);
      for (int g = 0; g < 3334; ++g) {
        const double d = pick.uniform(0.0, 1.0) < 0.5 ? 1.2e-3 : 1.6e-3;
        model.mesh.add_body("grain_" + std::to_string(g), BodyKind::grain, 0, grain_12gon(d),
                            Vec2{1.6e-3 * (g % 58), 1.6e-3 * (g / 58)});
      }
    } else {
      model.mesh.add_body(
          "block", BodyKind::block, 0,
          kind == block6 ? rectangle_tri6(0.2, 0.2, 200, 200) : rectangle_tri3(0.2, 0.2, 200, 200));
    }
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

void run_cst(benchmark::State& bs, Fixture& f, const CstSet& set) {
  omp_set_num_threads(static_cast<int>(bs.range(0)));
  const NodeView v = f.view();
  for (auto _ : bs) {
    benchmark::DoNotOptimize(add_cst_forces(set, f.model.laws, f.model.thickness, v));
    benchmark::ClobberMemory();
  }
  bs.counters["elements"] = static_cast<double>(set.size());
  bs.counters["grains_in_blocks"] = 0.0;
  for (const CstSet::GrainBlock& b : set.grain_blocks) bs.counters["grains_in_blocks"] += b.lanes;
  bs.counters["element_steps_per_s"] =
      benchmark::Counter(static_cast<double>(set.size()), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_cst(benchmark::State& bs) {
  static Fixture f(Fixture::block3);
  run_cst(bs, f, f.model.cst);
}

Fixture& grain_fixture() {
  static Fixture f(Fixture::grains);
  return f;
}

void BM_cst_grains(benchmark::State& bs) {
  Fixture& f = grain_fixture();
  run_cst(bs, f, f.model.cst);
}

void BM_cst_grains_general(benchmark::State& bs) {
  Fixture& f = grain_fixture();
  static const CstSet general = [&] {
    CstSet s = f.model.cst;
    s.grain_blocks.clear();
    return s;
  }();
  run_cst(bs, f, general);
}

void BM_composite(benchmark::State& bs) {
  static Fixture f(Fixture::block6);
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
BENCHMARK(BM_cst_grains)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_cst_grains_general)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_composite)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
