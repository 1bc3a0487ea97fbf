// Objectivity under large rigid rotation (PHYSICS.md 7.1 (b), (c)): an element is pre-stretched,
// then turned rigidly through 90 degrees in 1000 steps by prescribed nodal velocities (the chord
// velocity of the exact rotation, so that x^n is the rotated configuration to round-off). The
// Cauchy stress must follow R sigma_0 R^T to round-off at every step; an unstretched element must
// stay stress-free (|sigma|/E < 1e-12); with element viscosity eta > 0 the rigid spin must
// produce no viscous stress and no viscous dissipation. 3-node and composite elements.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "../support/continuum.hpp"
#include "gouge/element/composite.hpp"
#include "gouge/element/cst.hpp"

namespace {

using gouge::BodyMesh;
using gouge::Index;
using gouge::Mat2;
using gouge::Model;
using gouge::PlaneMode;
using gouge::State;
using gouge::Stepper;
using gouge::StressLaw;
using gouge::Vec2;
using gouge::test::fnorm;

constexpr double youngs = 1e6, poisson = 0.3, density = 1000.0, thickness = 0.01;

std::string node_constraint(Index i) {
  return fmt::format("n{}", i);
}

BodyMesh element(bool composite) {
  BodyMesh m;
  if (composite) {
    m.nodes = {{0.0, 0.0}, {1.0, 0.1}, {0.3, 0.9}, {0.5, 0.05}, {0.65, 0.5}, {0.15, 0.45}};
    m.tri6 = {{0, 1, 2, 3, 4, 5}};
  } else {
    m.nodes = {{0.0, 0.0}, {1.0, 0.1}, {0.3, 0.9}};
    m.tri3 = {{0, 1, 2}};
  }
  return m;
}

struct RotationResult {
  double worst_stress = 0.0;   // max_n |sigma^n - R_n sigma_0 R_n^T| / scale
  double worst_viscous = 0.0;  // max_n |sigma_visc^n| / (eta omega)
  double viscous_dissipation = 0.0;
  double sigma0_norm = 0.0;
};

RotationResult rotate(bool composite, const Mat2& stretch, double eta) {
  const gouge::test::SingleThread serial;
  const BodyMesh body = element(composite);
  Model model = gouge::test::one_body_model(
      body,
      gouge::test::make_material("m", density, youngs, poisson, PlaneMode::plane_strain, StressLaw::munjiza,
                                 eta),
      thickness);
  const Index n = static_cast<Index>(body.nodes.size());
  for (Index i = 0; i < n; ++i)
    model.constraints.push_back(gouge::test::fix(node_constraint(i), {i}, true, true));
  model.prepare();

  State s = State::at_rest(model);
  const Vec2 centre{0.4, 0.3};
  std::vector<Vec2> arm(n);  // stretched position relative to the centre of rotation
  for (Index i = 0; i < n; ++i) {
    arm[i] = stretch * model.mesh.reference(i) - centre;
    s.x[i] = centre.x + arm[i].x;
    s.y[i] = centre.y + arm[i].y;
  }
  const int steps = 1000;
  const double dt = 1e-5, dtheta = 0.5 * std::numbers::pi / steps, omega = dtheta / dt;
  Stepper st(model, s, dt);

  auto stress_of = [&](bool with_velocity) {
    // As the Stepper evaluates it: v^{k+1/2} with x^{k+1}, rates on the mid-step configuration.
    const gouge::NodeView view{s.x.data(),
                               s.y.data(),
                               with_velocity ? s.vx.data() : nullptr,
                               with_velocity ? s.vy.data() : nullptr,
                               nullptr,
                               nullptr,
                               0.5 * dt};
    std::vector<Mat2> out(1);
    if (composite) {
      gouge::composite_stress(model.composite, model.laws, view, out);
    } else {
      gouge::cst_stress(model.cst, model.laws, view, out);
    }
    return out[0];
  };
  RotationResult r;
  const Mat2 sigma0 = stress_of(false);
  r.sigma0_norm = fnorm(sigma0);
  const double scale = std::max(r.sigma0_norm, youngs);  // unstretched: compare with E
  for (int k = 0; k < steps; ++k) {
    // Velocity that takes x^k = c + R_k arm to x^{k+1} = c + R_{k+1} arm.
    const Mat2 step_map = Mat2::rotation((k + 1) * dtheta) - Mat2::rotation(k * dtheta);
    for (Index i = 0; i < n; ++i) {
      const Vec2 v = (1.0 / dt) * (step_map * arm[i]);
      st.set_velocity(node_constraint(i), v.x, v.y);
    }
    st.step(true);
    const Mat2 r_now = Mat2::rotation((k + 1) * dtheta);
    const Mat2 elastic = stress_of(false);
    r.worst_stress = std::max(r.worst_stress, fnorm(elastic - r_now * sigma0 * transpose(r_now)) / scale);
    if (eta > 0.0)
      r.worst_viscous = std::max(r.worst_viscous, fnorm(stress_of(true) - elastic) / (eta * omega));
  }
  r.viscous_dissipation = st.last_sample().ledger.viscous_dissipation;
  return r;
}

void check(bool composite) {
  const char* kind = composite ? "composite" : "3-node";
  const Mat2 stretch{1.25, 0.1, -0.05, 0.9};
  const RotationResult pre = rotate(composite, stretch, 0.0);
  std::printf(
      "%s, pre-stretched (|sigma_0| = %.4e Pa), 90 degrees in 1000 steps: max |sigma - R sigma_0 R^T| / "
      "|sigma_0| measured %.3e expected 0\n",
      kind, pre.sigma0_norm, pre.worst_stress);
  EXPECT_LT(pre.worst_stress, 1e-12);

  const RotationResult rest = rotate(composite, Mat2::identity(), 0.0);
  std::printf("%s, unstretched: max |sigma|/E measured %.3e expected < 1e-12\n", kind, rest.worst_stress);
  EXPECT_LT(rest.worst_stress, 1e-12);

  const double eta = 0.05 * youngs * 1e-5;  // viscous stress eta omega ~ 8e-3 E if D were the spin rate
  const RotationResult spin = rotate(composite, stretch, eta);
  std::printf(
      "%s, eta = %.3g Pa s: max |sigma_visc|/(eta omega) measured %.3e expected 0; viscous dissipation "
      "%.3e J expected 0\n",
      kind, eta, spin.worst_viscous, spin.viscous_dissipation);
  EXPECT_LT(spin.worst_viscous, 1e-10);
  EXPECT_LT(spin.worst_stress, 1e-12);
}

TEST(Rotation, ThreeNodeElementIsObjective) {
  check(false);
}
TEST(Rotation, CompositeElementIsObjective) {
  check(true);
}

}  // namespace
