// Rigid groups (the fault model's loading bars): the group moves as one body under the applied
// force and the forces of the bodies it touches, a locked axis follows its prescribed velocity,
// and the applied force's work is booked so that the energy balance closes.
#include <gtest/gtest.h>

#include <cstdio>

#include "gouge/core/error.hpp"
#include "gouge/mesh/generators.hpp"
#include "gouge/solver/stepper.hpp"

namespace {

using namespace gouge;

Model two_blocks() {
  Model m;
  Material soft;
  soft.name = "soft";
  soft.density = 1000.0;
  soft.youngs_modulus = 1e6;
  soft.poisson_ratio = 0.3;
  m.materials.push_back(soft);
  m.mesh.add_body("block", BodyKind::block, 0, rectangle_tri3(0.1, 0.05, 8, 4));
  return m;
}

TEST(RigidGroup, MovesUnderTheAppliedForceAsOneBody) {
  Model m = two_blocks();
  const auto& all = m.mesh.node_sets.at("block.all");
  m.rigid_groups.push_back({"bar", all, false, true, {0.0, 0.0}});
  m.prepare();
  State s = State::at_rest(m);
  const double dt = 1e-5, force = 2.0;  // N
  Stepper st(m, s, dt);
  st.set_group_force("bar", {0.0, force});
  const int n = 200;
  for (int i = 0; i < n; ++i) st.step(i == n - 1);
  const double mass = m.total_mass();
  const double a = force / mass;
  // Leap-frog from rest with constant acceleration: v^{n-1/2} = n a dt, y^n = a dt^2 n(n+1)/2.
  const double expected_v = n * a * dt;
  const double expected_y = a * dt * dt * n * (n + 1) / 2.0;
  std::printf("group velocity measured %.12e expected %.12e m/s\n", st.group_velocity("bar").y, expected_v);
  EXPECT_NEAR(st.group_velocity("bar").y, expected_v, 1e-12 * expected_v);
  for (Index v : all) {
    EXPECT_NEAR(s.y[v] - m.mesh.y0[v], expected_y, 1e-12 * expected_y);
    EXPECT_NEAR(s.x[v], m.mesh.x0[v], 1e-15);  // x is free: round-off from the translated coordinates only
  }
  // The reaction at the group is the applied force; the energy balance closes to round-off.
  const EnergySample& e = st.last_sample();
  std::printf("kinetic %.6e J, constraint work %.6e J, residual %.3e J\n", e.kinetic,
              e.ledger.constraint_work, e.balance_residual);
  EXPECT_NEAR(e.balance_residual, 0.0, 1e-6 * e.kinetic);
}

TEST(RigidGroup, LockedAxisFollowsItsVelocityAndCanBeReleased) {
  Model m = two_blocks();
  // The top row is the group; the rest of the block hangs from it.
  const auto& top = m.mesh.node_sets.at("block.top");
  m.rigid_groups.push_back({"bar", top, true, true, {0.0, 0.0}});
  m.prepare();
  State s = State::at_rest(m);
  Stepper st(m, s, 1e-5);
  st.set_group_axis("bar", 0, 0.0);
  st.set_group_axis("bar", 1, 0.01);
  for (int i = 0; i < 100; ++i) st.step();
  for (Index v : top) {
    EXPECT_NEAR(s.y[v] - m.mesh.y0[v], 100 * 1e-5 * 0.01, 1e-15);
    EXPECT_EQ(s.x[v], m.mesh.x0[v]);
  }
  // Release y: with no applied force, the group's momentum plus the block's is conserved.
  st.set_group_axis("bar", 1, std::nullopt);
  double p0 = 0.0;
  for (Index i = 0; i < m.mesh.node_count(); ++i) p0 += m.mass[i] * s.vy[i];
  for (int i = 0; i < 100; ++i) st.step();
  double p1 = 0.0;
  for (Index i = 0; i < m.mesh.node_count(); ++i) p1 += m.mass[i] * s.vy[i];
  std::printf("momentum before %.12e after %.12e kg m/s\n", p0, p1);
  EXPECT_NEAR(p1, p0, 1e-10 * std::abs(p0));
}

TEST(RigidGroup, OverlapWithAVelocityConstraintIsRefused) {
  Model m = two_blocks();
  const auto& top = m.mesh.node_sets.at("block.top");
  m.rigid_groups.push_back({"bar", top, false, true, {0.0, 0.0}});
  m.constraints.push_back({"fix", top, false, true, 0.0, 0.0});
  EXPECT_THROW(m.prepare(), Error);
}

}  // namespace
