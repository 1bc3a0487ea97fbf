// Tests of the leap-frog Stepper (solver/stepper.hpp, PHYSICS.md 1.1-1.3): the breathing mode of
// one free element oscillates at the discrete frequency of the central-difference scheme,
// prescribed velocities are imposed exactly, reactions equal the force needed (rigid pull,
// static weight), free fall under gravity follows the leap-frog solution exactly, mass damping
// follows its update formula and its dissipation closes the energy balance, loads and their
// factors, and the health check.
#include "gouge/solver/stepper.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

#include "../support/continuum.hpp"
#include "gouge/mesh/generators.hpp"
#include "gouge/solver/time_step.hpp"

namespace {

using gouge::BodyMesh;
using gouge::Index;
using gouge::Model;
using gouge::PlaneMode;
using gouge::State;
using gouge::Stepper;
using gouge::StressLaw;
using gouge::Vec2;
using gouge::test::error_of;
using gouge::test::fix;
using gouge::test::make_material;
using gouge::test::one_body_model;

constexpr double rho = 2000.0, youngs = 1e7, poisson = 0.25, thickness = 0.01;

// Equilateral triangle of side `side` centred at the origin.
BodyMesh equilateral(double side) {
  const double r = side / std::sqrt(3.0);
  BodyMesh m;
  for (int k = 0; k < 3; ++k) {
    const double a = 0.5 * std::numbers::pi + 2.0 * std::numbers::pi * k / 3.0;
    m.nodes.push_back({r * std::cos(a), r * std::sin(a)});
  }
  m.tri3 = {{0, 1, 2}};
  m.node_sets["all"] = {0, 1, 2};
  return m;
}

Model triangle_model(double side = 0.1) {
  return one_body_model(equilateral(side), make_material("m", rho, youngs, poisson, PlaneMode::plane_stress),
                        thickness);
}

// Uniform dilatation of an equilateral triangle is an eigenmode. Small strain: sigma = 2(lambda* +
// mu) eps I, energy A t 2(lambda* + mu) eps^2, kinetic (1/2)(rho A t/3) side^2 deps^2, so
// omega^2 = 12 (lambda* + mu)/(rho side^2). Leap-frog: sin(omega_h dt/2) = omega dt/2.
TEST(Stepper, BreathingModeHasTheLeapFrogFrequency) {
  const gouge::test::SingleThread serial;  // many small kernel calls, see SingleThread
  const double side = 0.1;
  Model model = triangle_model(side);
  model.prepare();
  const double mu = youngs / (2.0 * (1.0 + poisson)), lambda = youngs * poisson / (1.0 - poisson * poisson);
  const double omega = std::sqrt(12.0 * (lambda + mu) / (rho * side * side));
  const double dt = 0.2 / omega;
  const double omega_h = 2.0 / dt * std::asin(0.5 * omega * dt);
  State s = State::at_rest(model);
  const double eps0 = 1e-6;
  for (Index i = 0; i < 3; ++i) {
    s.x[i] *= 1.0 + eps0;
    s.y[i] *= 1.0 + eps0;
  }
  Stepper st(model, s, dt);
  const double r0 = std::hypot(model.mesh.x0[0], model.mesh.y0[0]);
  auto strain = [&] { return std::hypot(s.x[0], s.y[0]) / r0 - 1.0; };
  std::vector<double> crossings;
  double prev = strain(), e0 = 0.0, worst_energy = 0.0;
  for (int n = 0; n < 3000; ++n) {
    const double t = s.time;
    st.step(true);
    if (n == 0) e0 = st.last_sample().total();
    worst_energy = std::max(worst_energy, std::abs(st.last_sample().total() - e0) / e0);
    const double now = strain();
    if ((prev > 0.0) != (now > 0.0)) crossings.push_back(t + dt * prev / (prev - now));
    prev = now;
  }
  ASSERT_GT(crossings.size(), 20u);
  const double period =
      2.0 * (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  const double expected = 2.0 * std::numbers::pi / omega_h;
  std::printf("breathing mode: period measured %.9e s expected %.9e s (continuous-time %.9e s)\n", period,
              expected, 2.0 * std::numbers::pi / omega);
  std::printf("breathing mode: max |E - E0|/E0 measured %.3e expected ~(omega dt)^2/4 = %.3e\n", worst_energy,
              0.25 * (omega * dt) * (omega * dt));
  EXPECT_NEAR(period, expected, 1e-6 * expected);
  EXPECT_LT(worst_energy, 0.25 * (omega * dt) * (omega * dt) * 1.1);
  // The three nodes keep the shape: rigid motion and rotation are not excited.
  EXPECT_NEAR(std::hypot(s.x[1], s.y[1]), std::hypot(s.x[0], s.y[0]), 1e-15);
  EXPECT_NEAR(s.x[0], 0.0, 1e-15 * r0);
}

TEST(Stepper, PrescribedVelocityIsImposedExactly) {
  const gouge::test::SingleThread serial;  // many small kernel calls, see SingleThread
  Model model = one_body_model(gouge::rectangle_tri3(2.0, 1.0, 4, 2),
                               make_material("m", rho, youngs, poisson, PlaneMode::plane_stress), thickness);
  const auto& body = gouge::rectangle_tri3(2.0, 1.0, 4, 2);
  model.constraints.push_back(fix("clamp", body.node_sets.at("left"), true, true));
  model.constraints.push_back(fix("pull", body.node_sets.at("right"), true, false, 0.01));
  model.prepare();
  const auto& right = model.mesh.node_set("body.right");
  const auto& left = model.mesh.node_set("body.left");
  State s = State::at_rest(model);
  const double dt = 0.3 * gouge::element_stable_time_step(model).dt;
  Stepper st(model, s, dt);
  for (int n = 0; n < 200; ++n) st.step();
  for (Index v : right) {
    EXPECT_EQ(s.vx[v], 0.01);
    // Positions accumulate x += dt v: exact up to the rounding of 200 additions.
    EXPECT_NEAR(s.x[v], model.mesh.x0[v] + 200 * dt * 0.01, 1e-13 * s.x[v]);
  }
  for (Index v : left) {
    EXPECT_EQ(s.vx[v], 0.0);
    EXPECT_EQ(s.vy[v], 0.0);
    EXPECT_EQ(s.x[v], model.mesh.x0[v]);
    EXPECT_EQ(s.y[v], model.mesh.y0[v]);
  }
  // y of the pulled nodes is free: the bar contracts laterally.
  EXPECT_NE(s.vy[right.back()], 0.0);
  st.set_velocity("pull", -0.02, 123.0);
  st.step();
  for (Index v : right) EXPECT_EQ(s.vx[v], -0.02);
  EXPECT_NE(s.vy[right.back()], 123.0);
  EXPECT_CONTAINS(error_of([&] { st.set_velocity("push", 0.0, 0.0); }), "push");
}

// A rigid triangle pulled from rest to velocity V in x: the reaction is m V/dt per node in the
// first step (plus alpha m V/2 with mass damping), then alpha m V; its work is the kinetic energy
// given (plus the energy damped).
TEST(Stepper, ReactionIsTheForceNeeded) {
  const gouge::test::SingleThread serial;  // many small kernel calls, see SingleThread
  const double side = 0.1;
  for (double alpha : {0.0, 40.0}) {
    Model model = triangle_model(side);
    model.gravity = {0.0, -9.81};
    model.constraints.push_back(fix("drive", {0, 1, 2}, true, false, 0.5));
    model.prepare();
    const double area = std::sqrt(3.0) / 4.0 * side * side;
    const double m = rho * area * thickness / 3.0;
    State s = State::at_rest(model);
    const double dt = 1e-5;
    Stepper st(model, s, dt);
    st.set_mass_damping(alpha);
    st.step();
    const Vec2 r1 = st.reaction("drive");
    const double expected1 = 3.0 * m * (0.5 / dt + 0.5 * alpha * 0.5);
    std::printf("alpha = %g: first-step reaction measured %.12e N expected %.12e N\n", alpha, r1.x,
                expected1);
    EXPECT_NEAR(r1.x, expected1, 1e-12 * expected1);
    EXPECT_EQ(r1.y, 0.0);
    for (int n = 0; n < 10; ++n) st.step(true);
    const Vec2 r2 = st.reaction("drive");
    std::printf("alpha = %g: steady reaction measured %.12e N expected %.12e N\n", alpha, r2.x,
                3.0 * m * alpha * 0.5);
    EXPECT_NEAR(r2.x, 3.0 * m * alpha * 0.5, 1e-9 * 3.0 * m * 0.5 / dt);
    // The y motion is free fall with damping, unaffected by the x constraint.
    EXPECT_NE(s.vy[0], 0.0);
    // Without damping the reaction works only in the first step: (m V/dt)(V/2) dt per node.
    const double work = st.last_sample().ledger.constraint_work;
    std::printf("alpha = %g: constraint work measured %.12e J (M V^2/2 = %.12e J)\n", alpha, work,
                0.5 * 3.0 * m * 0.25);
    if (alpha == 0.0) {
      EXPECT_NEAR(work, 0.5 * 3.0 * m * 0.25, 1e-14);
    }
    EXPECT_LT(std::abs(st.last_sample().balance_residual), 1e-9 * st.last_sample().kinetic);
  }
}

// A block resting on a clamped base under gravity: at equilibrium the reactions carry its weight.
TEST(Stepper, StaticReactionsCarryTheWeight) {
  const gouge::test::SingleThread serial;  // many small kernel calls, see SingleThread
  const BodyMesh body = gouge::rectangle_tri3(0.4, 0.2, 4, 2);
  Model model =
      one_body_model(body, make_material("m", rho, youngs, poisson, PlaneMode::plane_stress), thickness);
  model.gravity = {1.5, -9.81};
  model.constraints.push_back(fix("base", body.node_sets.at("bottom"), true, true));
  model.prepare();
  State s = State::at_rest(model);
  Stepper st(model, s, 0.5 * gouge::element_stable_time_step(model).dt);
  const double weight = rho * 0.4 * 0.2 * thickness * 9.81;
  gouge::test::RelaxOptions opt;
  opt.force_tolerance = 1e-12 * weight;
  const auto r = gouge::test::relax(model, s, st, opt);
  ASSERT_TRUE(r.converged) << r.residual;
  const Vec2 reaction = st.reaction("base");
  const double mass = rho * 0.4 * 0.2 * thickness;
  std::printf("static block: reaction (%.10e, %.10e) N expected (%.10e, %.10e) N after %llu steps\n",
              reaction.x, reaction.y, -mass * 1.5, mass * 9.81, static_cast<unsigned long long>(r.steps));
  EXPECT_NEAR(model.total_mass(), mass, 1e-14 * mass);
  EXPECT_NEAR(reaction.x, -mass * 1.5, 1e-9 * weight);
  EXPECT_NEAR(reaction.y, mass * 9.81, 1e-9 * weight);
}

// Constant force, leap-frog: v^{n+1/2} = v^{-1/2} + (n+1) g dt and x^n = x^0 + n dt v^{-1/2} +
// g dt^2 n(n+1)/2. State::at_rest starts with v^{-1/2} = 0, so the body falls g dt^2 n(n+1)/2 =
// g t^2/2 + g dt t/2; starting instead from v^{-1/2} = -g dt/2 (at rest at t = 0, the
// central-difference initialisation) gives exactly g t^2/2.
TEST(Stepper, FreeFallFollowsTheLeapFrogSolution) {
  const gouge::test::SingleThread serial;  // many small kernel calls, see SingleThread
  const double g = 9.81, dt = 1e-3;
  const int steps = 1000;
  for (bool centred : {false, true}) {
    Model model = triangle_model();
    model.gravity = {0.0, -g};
    model.prepare();
    State s = State::at_rest(model);
    if (centred) std::fill(s.vy.begin(), s.vy.end(), 0.5 * g * dt);
    Stepper st(model, s, dt);
    double worst_balance = 0.0;
    for (int n = 0; n < steps; ++n) {
      st.step(true);
      worst_balance = std::max(worst_balance, std::abs(st.last_sample().balance_residual));
    }
    const double t = steps * dt;
    const double drop = model.mesh.y0[0] - s.y[0];
    const double expected = centred ? 0.5 * g * t * t : g * dt * dt * steps * (steps + 1) / 2.0;
    std::printf("free fall (%s): drop after %d steps measured %.15e m expected %.15e m (g t^2/2 = %.15e m)\n",
                centred ? "v^{-1/2} = -g dt/2" : "at rest, v^{-1/2} = 0", steps, drop, expected,
                0.5 * g * t * t);
    // Exact up to the rounding accumulated by 1000 position updates.
    EXPECT_NEAR(drop, expected, 1e-12 * expected);
    EXPECT_NEAR(s.x[0], model.mesh.x0[0], 1e-14);
    // Kinetic energy from vbar, the work of gravity and the strain energy (zero) balance exactly.
    const double scale = 0.5 * model.total_mass() * g * g * t * t;
    std::printf("free fall: max |balance residual| / KE measured %.3e expected 0\n", worst_balance / scale);
    EXPECT_LT(worst_balance, 1e-12 * scale);
    EXPECT_LT(st.strain_energy(), 1e-15 * scale);
  }
}

TEST(Stepper, MassDampingFollowsItsUpdateFormula) {
  const gouge::test::SingleThread serial;  // many small kernel calls, see SingleThread
  Model model = triangle_model();
  model.prepare();
  State s = State::at_rest(model);
  const double v0 = 0.3, alpha = 50.0, dt = 1e-4;
  std::fill(s.vx.begin(), s.vx.end(), v0);
  Stepper st(model, s, dt);
  st.set_mass_damping(alpha);
  EXPECT_EQ(st.mass_damping(), alpha);
  const double ratio = (1.0 - 0.5 * alpha * dt) / (1.0 + 0.5 * alpha * dt);
  double x_expected = model.mesh.x0[0], e0 = 0.0, worst = 0.0;
  const int steps = 500;
  for (int n = 0; n < steps; ++n) {
    st.step(true);
    if (n == 0) e0 = st.last_sample().kinetic + st.last_sample().ledger.damping_dissipation;
    x_expected += dt * v0 * std::pow(ratio, n + 1);
    worst = std::max(worst, std::abs(st.last_sample().balance_residual));
  }
  const double v_expected = v0 * std::pow(ratio, steps);
  std::printf("mass damping: v after %d steps measured %.15e expected %.15e (exp(-alpha t) = %.15e)\n", steps,
              s.vx[0], v_expected, v0 * std::exp(-alpha * steps * dt));
  EXPECT_NEAR(s.vx[0], v_expected, 1e-13 * v0);
  EXPECT_NEAR(s.x[0], x_expected, 1e-15);
  // The damping dissipation accounts for the kinetic energy lost: the balance residual is of order
  // (alpha dt)^2 of the initial energy.
  std::printf("mass damping: max |balance residual| / E0 measured %.3e expected < (alpha dt)^2 = %.3e\n",
              worst / e0, alpha * alpha * dt * dt);
  EXPECT_LT(worst / e0, alpha * alpha * dt * dt);
  EXPECT_CONTAINS(error_of([&] { st.set_mass_damping(-1.0); }), "alpha");
}

TEST(Stepper, LoadsAndLoadFactors) {
  const BodyMesh body = gouge::rectangle_tri3(1.0, 0.5, 2, 1);
  Model model =
      one_body_model(body, make_material("m", rho, youngs, poisson, PlaneMode::plane_stress), thickness);
  gouge::NodalForce nf;
  nf.name = "point";
  nf.nodes = {0};
  nf.force = {2.0, -1.0};
  model.nodal_forces.push_back(nf);
  model.mesh.finalize();  // resolves the edge sets
  gouge::EdgeLoad press;
  press.name = "press";
  press.edges = model.mesh.edge_set("body.top");
  press.pressure = 1000.0;
  press.traction = {300.0, 0.0};
  model.edge_loads.push_back(press);
  model.prepare();
  State s = State::at_rest(model);
  const double dt = 1e-6;
  Stepper st(model, s, dt);
  st.set_load_factor("point", 0.5);
  st.step();
  // First step from rest with undeformed elements: v^{1/2} = dt f/m, so sum m v/dt is the resultant.
  Vec2 resultant;
  for (Index i = 0; i < model.mesh.node_count(); ++i)
    resultant += (model.mass[i] / dt) * Vec2{s.vx[i], s.vy[i]};
  // Top side, length 1: pressure 1000 Pa pushes down (-y), traction 300 Pa along +x, times thickness.
  const Vec2 expected{0.5 * 2.0 + 300.0 * 1.0 * thickness, 0.5 * -1.0 - 1000.0 * 1.0 * thickness};
  std::printf("load resultant measured (%.12e, %.12e) N expected (%.12e, %.12e) N\n", resultant.x,
              resultant.y, expected.x, expected.y);
  EXPECT_NEAR(resultant.x, expected.x, 1e-12);
  EXPECT_NEAR(resultant.y, expected.y, 1e-12);
  EXPECT_CONTAINS(error_of([&] { st.set_load_factor("nothing", 1.0); }), "nothing");
}

TEST(Stepper, HealthCheckNamesTheProblem) {
  Model model = triangle_model();
  model.prepare();
  State s = State::at_rest(model);
  Stepper st(model, s, 1e-6);
  EXPECT_NO_THROW(st.check_health());
  std::swap(s.x[1], s.x[2]);
  std::swap(s.y[1], s.y[2]);
  const std::string inverted = error_of([&] { st.check_health(); });
  EXPECT_CONTAINS(inverted, "inverted");
  EXPECT_CONTAINS(inverted, "'body'");
  s = State::at_rest(model);
  s.vx[2] = std::numeric_limits<double>::quiet_NaN();
  const std::string nan = error_of([&] { st.check_health(); });
  EXPECT_CONTAINS(nan, "node 2");
  EXPECT_CONTAINS(error_of([&] { Stepper bad(model, s, 0.0); }), "dt");
  Model unprepared = triangle_model();
  EXPECT_CONTAINS(error_of([&] { Stepper bad(unprepared, s, 1e-6); }), "not prepared");
}

}  // namespace
