// Verification of the contact model by collisions of two meshed elastic disks (PHYSICS.md 7.5):
//  - head-on, frictionless: kinetic + strain + penalty energy conserved within 0.5 % through the
//    collision, linear momentum to round-off; the post-impact rigid-body kinetic energy falls
//    short of the initial one by the energy left in internal vibration;
//  - oblique, with friction: the energy lost equals the frictional work sum(f_T v_r dt) within 1 %.
// Disks: E = 0.4 GPa, nu = 0.4, rho = 1150 (the paper's grains), radius 0.6 mm, 8 rings of
// elements (384 triangles, 48 boundary edges each), E_p = 10 E, no viscosity, dt = 0.3 x the
// stable step.
#include <gtest/gtest.h>

#include <cmath>

#include "gouge/contact/contact_model.hpp"
#include "gouge/solver/stepper.hpp"
#include "gouge/solver/time_step.hpp"
#include "test_contact_support.hpp"

namespace {

using namespace gouge;

struct CollisionResult {
  double initial = 0.0;                          // kinetic + strain + penalty at the first sample (J)
  double worst_drift = 0.0;                      // max |E(t) - E(0) + dissipated(t)| / E(0) over the run
  double final_total = 0.0;                      // kinetic + strain + penalty at the end
  double dissipated = 0.0;                       // frictional work (ledger)
  double momentum_error = 0.0;                   // max |P(t) - P(0)| / (m v)
  double rigid_before = 0.0, rigid_after = 0.0;  // translational + rotational KE of the disks
  double internal_after = 0.0;                   // final total - rigid KE after
  std::size_t most_points = 0;
  int steps = 0;
};

// Kinetic energy of the rigid motion of a body (translation of the centre of mass and rotation
// about it), from v^{n-1/2}.
double rigid_kinetic_energy(const Model& model, const State& state, Index body) {
  const contact_test::BodyMotion m = contact_test::body_motion(model, state, body);
  const Body& b = model.mesh.bodies[body];
  double inertia = 0.0, spin = 0.0;
  for (Index v = b.node_begin; v < b.node_end; ++v) {
    const Vec2 r = Vec2{state.x[v], state.y[v]} - m.position;
    const Vec2 u = Vec2{state.vx[v], state.vy[v]} - m.velocity;
    inertia += model.mass[v] * dot(r, r);
    spin += model.mass[v] * cross(r, u);
  }
  const double omega = spin / inertia;
  return 0.5 * m.mass * dot(m.velocity, m.velocity) + 0.5 * inertia * omega * omega;
}

CollisionResult collide(double offset_y, double mu) {
  contact_test::SerialScope serial;
  const double radius = 0.6e-3, speed = 0.1;
  Model model;
  model.materials.push_back(contact_test::elastic("grain", 1150.0, 0.4e9, 0.4));
  const BodyMesh disk = contact_test::disk_tri3(radius, 16);
  // Centres 2 R + 1 um apart, the right one offset_y higher: a gap of about 1 um.
  const double half_x = 0.5 * std::sqrt(std::pow(2.0 * radius + 1e-6, 2) - offset_y * offset_y);
  model.mesh.add_body("left", BodyKind::grain, 0, disk, {-half_x, 0.0});
  model.mesh.add_body("right", BodyKind::grain, 0, contact_test::rotated(disk, 0.13), {half_x, offset_y});
  model.prepare();
  ContactParams params;
  params.penalty = 10.0 * 0.4e9;
  params.set_friction_all(mu);
  const double dt =
      0.3 * std::min(element_stable_time_step(model).dt, contact_stable_time_step(model, params).dt);
  State state = State::at_rest(model);
  for (Index v = 0; v < model.mesh.node_count(); ++v)
    state.vx[v] = model.mesh.node_body[v] == 0 ? speed : -speed;
  ContactModel contact(model.mesh, model.thickness, params);
  Stepper stepper(model, state, dt);
  stepper.add_contributor(contact);

  CollisionResult r;
  r.rigid_before = rigid_kinetic_energy(model, state, 0) + rigid_kinetic_energy(model, state, 1);
  const double mass = model.total_mass();
  bool touched = false;
  int after = 0;
  for (int step = 0; step < 200000 && after < 200; ++step) {
    stepper.step(true);
    const EnergySample& s = stepper.last_sample();
    if (step == 0) r.initial = s.total();
    r.worst_drift = std::max(r.worst_drift, std::fabs(s.balance_residual) / r.initial);
    double px = 0.0, py = 0.0;
    for (Index v = 0; v < model.mesh.node_count(); ++v) {
      px += model.mass[v] * state.vx[v];
      py += model.mass[v] * state.vy[v];
    }
    r.momentum_error = std::max(r.momentum_error, std::hypot(px, py) / (0.5 * mass * speed));
    const std::size_t points = contact.active_point_count();
    r.most_points = std::max(r.most_points, points);
    if (points > 0) touched = true;
    if (touched && points == 0) ++after;
    r.final_total = s.total();
    r.dissipated = s.ledger.contact_dissipation;
    r.steps = step + 1;
  }
  EXPECT_TRUE(touched);
  EXPECT_EQ(after, 200) << "the disks did not separate";
  r.rigid_after = rigid_kinetic_energy(model, state, 0) + rigid_kinetic_energy(model, state, 1);
  r.internal_after = r.final_total - r.rigid_after;
  std::printf("dt = %.3e s, %d steps, up to %zu active points, %llu pair builds\n", dt, r.steps,
              r.most_points, static_cast<unsigned long long>(contact.rebuilds()));
  return r;
}

TEST(ContactCollision, HeadOnFrictionlessConservesEnergyAndMomentum) {
  const CollisionResult r = collide(0.0, 0.0);
  std::printf("energy: initial %.6e J, final %.6e J; largest |E(t) - E(0)| / E(0) = %.3e (expected < 5e-3)\n",
              r.initial, r.final_total, r.worst_drift);
  std::printf("momentum: largest |P(t)| / (m v / 2) = %.3e (expected round-off)\n", r.momentum_error);
  std::printf(
      "rigid-body KE after / before = %.5f (expected < 1); internal energy after = %.4e J = %.3f %% of the "
      "initial, rigid + internal = %.6f of the initial\n",
      r.rigid_after / r.rigid_before, r.internal_after, 100.0 * r.internal_after / r.initial,
      (r.rigid_after + r.internal_after) / r.initial);
  EXPECT_LT(r.worst_drift, 5e-3);
  EXPECT_LT(r.momentum_error, 1e-12);
  EXPECT_LT(r.rigid_after / r.rigid_before, 1.0);
  EXPECT_NEAR((r.rigid_after + r.internal_after) / r.initial, 1.0, 5e-3);
  EXPECT_EQ(r.dissipated, 0.0);
}

TEST(ContactCollision, ObliqueWithFrictionLosesTheFrictionalWork) {
  const CollisionResult r = collide(0.3e-3, 0.3);
  const double lost = r.initial - r.final_total;
  std::printf(
      "energy lost %.6e J, frictional work %.6e J: ratio %.5f (expected 1 within 1 %%); lost = %.3f %% of "
      "the initial energy\n",
      lost, r.dissipated, lost / r.dissipated, 100.0 * lost / r.initial);
  std::printf("momentum: largest |P(t)| / (m v / 2) = %.3e\n", r.momentum_error);
  EXPECT_GT(r.dissipated, 1e-3 * r.initial);  // friction did work
  EXPECT_NEAR(lost / r.dissipated, 1.0, 0.01);
  EXPECT_LT(r.momentum_error, 1e-12);
}

}  // namespace
