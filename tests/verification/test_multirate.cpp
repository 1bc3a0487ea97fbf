// Multi-rate plates (Stepper::set_composite_every, time.composite_every; docs/performance.md
// "Multi-rate plates"): the 6-node composite elements' forces computed once every k steps, at the
// positions x^n + (k - 1) dt/2 v^{n-1/2}, and held for those k steps. For a linear system the
// window's map is exactly the leap-frog map of step H = k dt (det 1, trace 2 - omega^2 H^2), so:
// - a free-free composite bar in its fundamental mode, with H at 0.5 of the stable step, keeps
//   its energy within 0.1 % over 100 periods (without the predictor the scheme has det
//   1 + omega^2 H^2/2 and its highest modes grow);
// - its phase runs ahead of the reference path (k = 1) by the leap-frog dispersion of the longer
//   step: omega_d = (2/H) asin(omega H/2), i.e. d(phi) = omega^3 (H^2 - dt^2) t / 24, measured
//   against that prediction within 15 %;
// - on the tiny fault-gouge model (plates, grains, foams, bars and contact), the positions after
//   the first 2 ms differ from the reference path by an amount that grows as k^2 - 1: each
//   doubling of k multiplies it by 3-6.5 (5 and 4.2 expected for 2 -> 4 -> 8);
// - the layer of elements with a node on a boundary edge is computed every step (a bar two
//   elements wide follows the reference path bit for bit);
// - a run saved in the middle of a window and restored goes on bit for bit;
// - with time.composite_from = "shear" the tiny model follows the reference path bit for bit
//   through consolidation, load ramp and relaxation, and holds the plates' forces from the first
//   step of shear on.
// The bar tests hold every element (set_composite_every(k, true)), the pure scheme.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "../support/continuum.hpp"
#include "gouge/io/case_config.hpp"
#include "gouge/io/config.hpp"
#include "gouge/mesh/generators.hpp"
#include "gouge/scenario/case.hpp"
#include "gouge/solver/time_step.hpp"

namespace {

using gouge::BodyMesh;
using gouge::Index;
using gouge::Model;
using gouge::PlaneMode;
using gouge::State;
using gouge::Stepper;

constexpr double youngs = 1e7, poisson = 0.3, density = 1000.0, thickness = 0.01;
constexpr double length = 10.0, width = 1.0, amplitude = 1e-3;

Model composite_bar() {
  Model model = gouge::test::one_body_model(
      gouge::rectangle_tri6(length, width, 20, 2),
      gouge::test::make_material("m", density, youngs, poisson, PlaneMode::plane_stress), thickness);
  model.prepare();
  return model;
}

// The fundamental longitudinal mode v_x = V cos(pi x / L) of the free-free bar.
State fundamental_mode(const Model& model) {
  State s = State::at_rest(model);
  for (Index v = 0; v < model.mesh.node_count(); ++v)
    s.vx[v] = amplitude * std::cos(std::numbers::pi * model.mesh.x0[v] / length);
  return s;
}

struct BarRun {
  std::vector<double> signal;  // left-half mean velocity after each step (m/s)
  double worst_drift = 0.0;    // max |E - E0| / E0 over the samples
  double dt = 0.0;
};

BarRun run_bar(int k, double dt, double duration) {
  const gouge::test::SingleThread serial;
  const Model model = composite_bar();
  State s = fundamental_mode(model);
  Stepper st(model, s, dt);
  st.set_composite_every(k, true);  // every element held: the pure scheme
  std::vector<Index> left;
  double left_mass = 0.0;
  for (Index v = 0; v < model.mesh.node_count(); ++v) {
    if (model.mesh.x0[v] < 0.5 * length) {
      left.push_back(v);
      left_mass += model.mass[v];
    }
  }
  BarRun r;
  r.dt = dt;
  const auto steps = static_cast<long>(std::ceil(duration / dt));
  double e0 = 0.0;
  for (long n = 0; n < steps; ++n) {
    // Energies on window starts (the held forces then belong to the positions they act at).
    const bool sample = n % (10 * k) == 0;
    st.step(sample);
    if (sample) {
      const double e = st.last_sample().total();
      if (n == 0) e0 = e;
      r.worst_drift = std::max(r.worst_drift, std::abs(e - e0) / e0);
    }
    double p = 0.0;
    for (Index v : left) p += model.mass[v] * s.vx[v];
    r.signal.push_back(p / left_mass);
  }
  return r;
}

double bar_stable_step() {
  return gouge::element_stable_time_step(composite_bar()).dt;
}

double bar_period() {
  return 2.0 * length / std::sqrt(youngs / density);
}

TEST(Multirate, CompositeBarWithHeldForcesConservesEnergyOver100Periods) {
  const double stable = bar_stable_step();
  const int k = 10;
  const BarRun r = run_bar(k, 0.05 * stable, 100.0 * bar_period());
  std::printf(
      "composite bar, forces every %d steps (H = %.2f of the stable step), 100 periods: max |E - E0|/E0 "
      "measured %.3e expected < 1e-3\n",
      k, k * 0.05, r.worst_drift);
  EXPECT_LT(r.worst_drift, 1e-3);
}

// Zero crossings of a signal sampled every dt (s), linearly interpolated.
std::vector<double> zero_crossings(const std::vector<double>& signal, double dt) {
  std::vector<double> out;
  for (std::size_t n = 1; n < signal.size(); ++n) {
    const double a = signal[n - 1], b = signal[n];
    if ((a < 0.0) != (b < 0.0)) out.push_back((static_cast<double>(n) - 1.0 + a / (a - b)) * dt);
  }
  return out;
}

TEST(Multirate, PhaseRunsAheadByTheLeapFrogDispersionOfTheLongStep) {
  const double stable = bar_stable_step();
  const double dt = 0.02 * stable;
  const double duration = 40.0 * bar_period();
  const BarRun ref = run_bar(1, dt, duration);
  const std::vector<double> t_ref = zero_crossings(ref.signal, dt);
  ASSERT_GE(t_ref.size(), 70u);
  // The mode's angular frequency from the reference run (the mesh's own, a little above pi c / L).
  const double omega =
      std::numbers::pi * static_cast<double>(t_ref.size() - 1) / (t_ref.back() - t_ref.front());
  for (int k : {8, 16}) {
    const BarRun r = run_bar(k, dt, duration);
    const std::vector<double> t_k = zero_crossings(r.signal, dt);
    ASSERT_EQ(t_k.size(), t_ref.size());
    // Least-squares slope of the lead t_ref - t_k against time: the relative frequency excess.
    double st = 0.0, sl = 0.0, stt = 0.0, stl = 0.0;
    const double m = static_cast<double>(t_ref.size());
    for (std::size_t i = 0; i < t_ref.size(); ++i) {
      const double lead = t_ref[i] - t_k[i];
      st += t_ref[i];
      sl += lead;
      stt += t_ref[i] * t_ref[i];
      stl += t_ref[i] * lead;
    }
    const double slope = (m * stl - st * sl) / (m * stt - st * st);
    const double h = k * dt;
    // The leap-frog of step H against that of step dt, relative to the mode's frequency.
    const double w_h = (2.0 / h) * std::asin(0.5 * omega * h);
    const double w_dt = (2.0 / dt) * std::asin(0.5 * omega * dt);
    const double predicted = (w_h - w_dt) / w_h;
    std::printf(
        "composite bar, forces every %d steps (H = %.2f of the stable step), 40 periods: frequency above "
        "the reference path by %.4e (relative), leap-frog dispersion of H predicts %.4e (ratio %.3f, "
        "expected 1 within 0.05)\n",
        k, k * 0.02, slope, predicted, slope / predicted);
    EXPECT_NEAR(slope / predicted, 1.0, 0.05);
  }
}

// The tiny fault-gouge preset with time.composite_every = k, stepped from the start for 2 ms
// (consolidation: the bars close, the plates meet the grains and the foams).
std::vector<double> tiny_positions(int k, long steps) {
  gouge::Config config = gouge::Config::from_file(std::string(GOUGE_SOURCE_DIR) + "/examples/tiny.toml");
  config.apply_override("time.composite_every=" + std::to_string(k));
  std::unique_ptr<gouge::Case> c = gouge::build_case(config);
  State s = State::at_rest(c->model);
  Stepper st(c->model, s, c->dt);
  st.set_composite_every(c->composite_every);
  c->start(st, s);
  for (long n = 0; n < steps; ++n) {
    c->before_step(st, s);
    st.step(false);
  }
  std::vector<double> out = s.x;
  out.insert(out.end(), s.y.begin(), s.y.end());
  return out;
}

TEST(Multirate, FaultModelDepartsFromTheReferenceAsTheSquareOfTheHoldingTime) {
  const long steps = 20000;
  const std::vector<double> ref = tiny_positions(1, steps);
  std::vector<double> error;
  for (int k : {2, 4, 8}) {
    const std::vector<double> x = tiny_positions(k, steps);
    double worst = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double d = std::abs(x[i] - ref[i]);
      if (!(d <= worst)) worst = d;  // NaN included
    }
    error.push_back(worst);
  }
  std::printf(
      "tiny fault model, 2 ms: largest position difference from k = 1: k = 2 %.3e m, k = 4 %.3e m, k = 8 "
      "%.3e m; ratios %.2f and %.2f (expected (k^2 - 1) ratios 5 and 4.2, accepted 3 to 6.5)\n",
      error[0], error[1], error[2], error[1] / error[0], error[2] / error[1]);
  EXPECT_GT(error[0], 0.0);
  EXPECT_GT(error[1] / error[0], 3.0);
  EXPECT_LT(error[1] / error[0], 6.5);
  EXPECT_GT(error[2] / error[1], 3.0);
  EXPECT_LT(error[2] / error[1], 6.5);
}

// The surface layer (elements with a node on a boundary edge) is computed every step: in a bar
// two elements wide every element is on the surface, so k = 10 follows the reference path bit
// for bit; six elements wide, the inner four rows are held and the paths part.
TEST(Multirate, SurfaceLayerIsComputedEveryStep) {
  const gouge::test::SingleThread serial;
  for (int rows : {2, 6}) {
    Model model = gouge::test::one_body_model(
        gouge::rectangle_tri6(length, width, 20, rows),
        gouge::test::make_material("m", density, youngs, poisson, PlaneMode::plane_stress), thickness);
    model.prepare();
    const double dt = 0.05 * gouge::element_stable_time_step(model).dt;
    State a = fundamental_mode(model), b = fundamental_mode(model);
    Stepper sa(model, a, dt), sb(model, b, dt);
    sb.set_composite_every(10);
    for (int n = 0; n < 200; ++n) {
      sa.step(false);
      sb.step(false);
    }
    double worst = 0.0;
    for (Index v = 0; v < model.mesh.node_count(); ++v) worst = std::max(worst, std::abs(a.x[v] - b.x[v]));
    std::printf(
        "composite bar %d elements wide, 200 steps with k = 10: largest difference from k = 1 %.3e m\n", rows,
        worst);
    if (rows == 2) {
      EXPECT_EQ(worst, 0.0);
    } else {
      EXPECT_GT(worst, 0.0);
    }
  }
}

TEST(Multirate, RestoredInTheMiddleOfAWindowGoesOnBitForBit) {
  const gouge::test::SingleThread serial;
  const Model model = composite_bar();
  const double dt = 0.05 * bar_stable_step();
  const int k = 4;
  State a = fundamental_mode(model);
  Stepper sa(model, a, dt);
  sa.set_composite_every(k, true);
  for (int n = 0; n < 10; ++n) sa.step(false);  // 2 steps into the third window
  gouge::Blob blob;
  sa.save(blob);
  State b = a;
  for (int n = 0; n < 7; ++n) sa.step(false);

  Stepper sb(model, b, dt);
  sb.set_composite_every(k, true);
  sb.restore(blob);
  for (int n = 0; n < 7; ++n) sb.step(false);
  for (Index v = 0; v < model.mesh.node_count(); ++v) {
    ASSERT_EQ(a.x[v], b.x[v]) << v;
    ASSERT_EQ(a.vy[v], b.vy[v]) << v;
  }
}

}  // namespace

namespace {

TEST(Multirate, FromShearFollowsTheReferencePathUntilShearBegins) {
  const gouge::test::SingleThread serial;
  auto tiny = [](const std::vector<std::string>& overrides) {
    gouge::Config config = gouge::Config::from_file(std::string(GOUGE_SOURCE_DIR) + "/examples/tiny.toml");
    for (const std::string& o : overrides) config.apply_override(o);
    return gouge::build_case(config);
  };
  // time.composite_from = "start" (the default): held from the first step.
  {
    std::unique_ptr<gouge::Case> c = tiny({"time.composite_every=4"});
    State s = State::at_rest(c->model);
    Stepper st(c->model, s, c->dt);
    st.set_composite_every(c->composite_every);
    c->start(st, s);
    EXPECT_EQ(st.composite_every(), 4);
  }
  std::unique_ptr<gouge::Case> ref = tiny({});
  std::unique_ptr<gouge::Case> late = tiny({"time.composite_every=4", "time.composite_from=shear"});
  State a = State::at_rest(ref->model), b = State::at_rest(late->model);
  Stepper sa(ref->model, a, ref->dt), sb(late->model, b, late->dt);
  sa.set_composite_every(ref->composite_every);
  sb.set_composite_every(late->composite_every);
  ref->start(sa, a);
  late->start(sb, b);
  auto largest_difference = [&] {
    double worst = 0.0;
    for (Index v = 0; v < ref->model.mesh.node_count(); ++v) {
      const double d = std::max(std::abs(a.x[v] - b.x[v]), std::abs(a.y[v] - b.y[v]));
      if (!(d <= worst)) worst = d;  // NaN included
    }
    return worst;
  };
  long steps = 0;
  const long most = 400000;
  for (; steps < most; ++steps) {
    ref->before_step(sa, a);
    late->before_step(sb, b);
    ASSERT_EQ(ref->phase(a), late->phase(b)) << "step " << steps;
    if (late->phase(b) == "shear") break;
    ASSERT_EQ(sb.composite_every(), 1) << "step " << steps << ", phase " << late->phase(b);
    sa.step(false);
    sb.step(false);
  }
  ASSERT_LT(steps, most) << "the tiny preset did not reach shear";
  const double before = largest_difference();
  EXPECT_EQ(before, 0.0);
  EXPECT_EQ(sb.composite_every(), 4);
  for (int n = 0; n < 2000; ++n) {
    ref->before_step(sa, a);
    late->before_step(sb, b);
    sa.step(false);
    sb.step(false);
  }
  const double after = largest_difference();
  std::printf(
      "tiny fault model, time.composite_every = 4 from shear: %ld steps to the start of shear, largest "
      "position difference from k = 1 there %.3e m (expected 0), 2,000 steps later %.3e m (expected > 0)\n",
      steps, before, after);
  EXPECT_GT(after, 0.0);
}

}  // namespace
