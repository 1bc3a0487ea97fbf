// Verification of friction and of the friction history on an incline (PHYSICS.md 7.7 and 7.9 (c)):
//  - a block on a 30 degree incline under gravity slides with mu = 0.3 at a = g (sin - mu cos)
//    within 1 %, and the acceleration does not change when the incline's mesh is refined 4 times
//    (the target points then cross four times as many contactor elements);
//  - with mu = 0.7 (> tan 30 degrees) the block sticks: its bottom nodes move less than the elastic
//    creep bound mu f_N l_c / (A E_p t) of the tangential springs;
//  - a disk rolls down the incline without slipping at a = g sin / (1 + I/(m R^2)), I the moment of
//    inertia of the disk's own lumped masses, within 2 %.
// The incline is horizontal and fixed; gravity is tilted by 30 degrees (g = 9.81 m/s^2), ramped up
// over the first 2 ms so that the start is quasi-static. Materials: E = 10 MPa, nu = 0.25,
// rho = 2000 kg/m^3 (stiff for these loads: strains below 1e-4), E_p = 10 E.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "gouge/contact/contact_model.hpp"
#include "gouge/mesh/generators.hpp"
#include "gouge/solver/stepper.hpp"
#include "gouge/solver/time_step.hpp"
#include "test_contact_support.hpp"

namespace {

using namespace gouge;

constexpr double g = 9.81;
constexpr double theta = std::numbers::pi / 6.0;
constexpr double youngs = 1e7, density = 2000.0;
constexpr double ramp = 2e-3;  // s

struct Incline {
  Model model;
  ContactParams params;
  Index body = 0;  // the block or the disk
  double dt = 0.0;
};

// A fixed incline of 80 x 4 mm (top at y = 0) meshed with cells of `cell` metres, and `top` placed
// on it with the static penetration of its weight.
Incline make_incline(double cell, const BodyMesh& top, Vec2 at, double mu) {
  Incline s;
  s.model.materials.push_back(contact_test::elastic("stiff", density, youngs, 0.25));
  const double length = 80e-3, height = 4e-3;
  s.model.mesh.add_body("incline", BodyKind::plate, 0,
                        rectangle_tri3(length, height, static_cast<int>(std::lround(length / cell)),
                                       static_cast<int>(std::lround(height / cell))),
                        {-20e-3, -height});
  s.body = s.model.mesh.add_body("top", BodyKind::block, 0, top, at);
  VelocityConstraint fixed;
  fixed.name = "incline";
  fixed.nodes = s.model.mesh.node_set("incline.all");
  fixed.constrain_x = fixed.constrain_y = true;
  s.model.constraints.push_back(fixed);
  s.model.prepare();
  s.params.penalty = 10.0 * youngs;
  s.params.set_friction_all(mu);
  s.dt = 0.3 * std::min(element_stable_time_step(s.model).dt, contact_stable_time_step(s.model, s.params).dt);
  return s;
}

struct Slide {
  double acceleration = 0.0;   // fitted, m/s^2, along the incline
  double travel = 0.0;         // m
  double bottom_motion = 0.0;  // largest |x - x(ramp end)| of the bottom nodes after the ramp (m)
  double creep_bound = 0.0;    // mu lambda l_c, largest over the active points at the end (m)
  double normal_force = 0.0;   // total normal contact force on the body at the end (N)
  std::uint64_t rebuilds = 0;
  int steps = 0;
};

// Runs for `duration`; with `settle` > 0, mass damping alpha = 5000 1/s (about twice the bounce
// frequency of the body on the contact springs) acts until t = settle and the bottom nodes'
// motion is measured from then on.
Slide run(Incline& s, double duration, const std::vector<Index>& bottom = {}, double settle = 0.0) {
  contact_test::SerialScope serial;
  State state = State::at_rest(s.model);
  ContactModel contact(s.model.mesh, s.model.thickness, s.params);
  Stepper stepper(s.model, state, s.dt);
  stepper.add_contributor(contact);
  const Vec2 full{g * std::sin(theta), -g * std::cos(theta)};
  std::vector<double> t, v;
  std::vector<double> bottom_x0;
  Slide r;
  const double x_start = contact_test::body_motion(s.model, state, s.body).position.x;
  const int steps = static_cast<int>(std::ceil(duration / s.dt));
  const double start = std::max(ramp, settle);
  for (int n = 0; n < steps; ++n) {
    const double time = state.time;
    s.model.gravity = std::min(1.0, time / ramp) * full;
    stepper.set_mass_damping(time < settle ? 5000.0 : 0.0);
    stepper.step();
    if (state.time >= start && bottom_x0.empty()) {
      for (Index b : bottom) bottom_x0.push_back(state.x[b]);
    }
    if (!bottom_x0.empty()) {
      for (std::size_t k = 0; k < bottom.size(); ++k) {
        r.bottom_motion = std::max(r.bottom_motion, std::fabs(state.x[bottom[k]] - bottom_x0[k]));
      }
    }
    if (state.time > start + 2e-3 && n % 10 == 0) {
      t.push_back(state.time - 0.5 * s.dt);  // v holds v^{n+1/2}
      v.push_back(contact_test::body_motion(s.model, state, s.body).velocity.x);
    }
  }
  r.acceleration = contact_test::slope(t, v);
  r.travel = contact_test::body_motion(s.model, state, s.body).position.x - x_start;
  for (const ContactPoint& p : contact.contact_points()) {
    const Tri3& c = contact.triangles().nodes[p.contactor];
    double shortest = INFINITY;
    for (int k = 0; k < 3; ++k) {
      shortest = std::min(shortest, std::hypot(state.x[c[(k + 1) % 3]] - state.x[c[k]],
                                               state.y[c[(k + 1) % 3]] - state.y[c[k]]));
    }
    const double lambda = std::min({p.lambda[0], p.lambda[1], p.lambda[2]});
    r.creep_bound = std::max(r.creep_bound,
                             s.params.friction_between(BodyKind::plate, BodyKind::block) * lambda * shortest);
    r.normal_force += p.normal_force;
  }
  r.rebuilds = contact.rebuilds();
  r.steps = steps;
  return r;
}

// The block: 20 x 10 mm on 10 x 5 cells, resting on the incline with the penetration that carries
// its weight (both roles: E_p t L delta (1/h_incline + 1/h_block) = m g cos theta).
Incline block_on_incline(double cell, double mu) {
  const double width = 20e-3, height = 10e-3, h_block = 2e-3;
  const double delta =
      density * height * g * std::cos(theta) / (10.0 * youngs * (1.0 / cell + 1.0 / h_block));
  return make_incline(cell, rectangle_tri3(width, height, 10, 5), {0.0, -delta}, mu);
}

TEST(ContactIncline, BlockSlidesWithTheCoulombAcceleration) {
  const double expected = g * (std::sin(theta) - 0.3 * std::cos(theta));
  double previous = 0.0;
  for (double cell : {2e-3, 0.5e-3}) {
    Incline s = block_on_incline(cell, 0.3);
    const Slide r = run(s, 40e-3);
    std::printf(
        "incline cells %.1f mm: a = %.5f m/s^2, expected g (sin 30 - 0.3 cos 30) = %.5f m/s^2 "
        "(error %+.3f %%); slid %.3f mm = %.1f incline elements; dt %.3e s, %d steps, %llu pair builds\n",
        cell * 1e3, r.acceleration, expected, 100.0 * (r.acceleration / expected - 1.0), r.travel * 1e3,
        r.travel / cell, s.dt, r.steps, static_cast<unsigned long long>(r.rebuilds));
    EXPECT_NEAR(r.acceleration / expected, 1.0, 0.01);
    if (previous != 0.0) {
      std::printf("refined / coarse incline: a ratio %.5f\n", r.acceleration / previous);
      EXPECT_NEAR(r.acceleration / previous, 1.0, 0.002);
    }
    previous = r.acceleration;
  }
}

TEST(ContactIncline, BlockSticksBelowTheCreepBound) {
  Incline s = block_on_incline(2e-3, 0.7);
  std::vector<Index> bottom;
  const Body& b = s.model.mesh.bodies[s.body];
  for (Index v = b.node_begin; v < b.node_end; ++v) {
    if (s.model.mesh.y0[v] < 1e-6) bottom.push_back(v);
  }
  const Slide r = run(s, 25e-3, bottom, 5e-3);
  const double weight = s.model.body_mass(s.body) * g;
  std::printf(
      "mu = 0.7 > tan 30 = 0.577: bottom nodes moved at most %.3e m in 20 ms after settling; creep bound mu "
      "lambda "
      "l_c = %.3e m; block travel %.3e m (sliding at mu = 0.3 would give %.3e m); normal force %.4f N, "
      "m g cos 30 = %.4f N\n",
      r.bottom_motion, r.creep_bound, r.travel,
      0.5 * g * (std::sin(theta) - 0.3 * std::cos(theta)) * std::pow(20e-3, 2), r.normal_force,
      weight * std::cos(theta));
  EXPECT_LT(r.bottom_motion, r.creep_bound);
  EXPECT_NEAR(r.normal_force / (weight * std::cos(theta)), 1.0, 0.02);
}

TEST(ContactIncline, DiskRollsWithoutSlipping) {
  const double radius = 10e-3;
  const BodyMesh disk = contact_test::disk_tri3(radius, 12);
  // Static penetration: only an estimate (the contact patch is a few points); the start is ramped.
  Incline s = make_incline(1e-3, disk, {0.0, radius - 1e-8}, 0.6);
  const Body& b = s.model.mesh.bodies[s.body];
  double mass = 0.0, inertia = 0.0;
  Vec2 centre;
  for (Index v = b.node_begin; v < b.node_end; ++v) {
    mass += s.model.mass[v];
    centre += s.model.mass[v] * s.model.mesh.reference(v);
  }
  centre *= 1.0 / mass;
  for (Index v = b.node_begin; v < b.node_end; ++v) {
    const Vec2 r = s.model.mesh.reference(v) - centre;
    inertia += s.model.mass[v] * dot(r, r);
  }
  const double ratio = inertia / (mass * radius * radius);
  const double expected = g * std::sin(theta) / (1.0 + ratio);
  const Slide r = run(s, 60e-3);
  std::printf(
      "rolling disk: a = %.5f m/s^2, expected g sin 30 / (1 + I/(m R^2)) = %.5f m/s^2 with I/(m R^2) = %.4f "
      "from the lumped masses (error %+.3f %%; uniform disk 2/3 g sin 30 = %.5f); rolled %.2f mm = %.1f "
      "boundary edges; dt %.3e s, %d steps\n",
      r.acceleration, expected, ratio, 100.0 * (r.acceleration / expected - 1.0),
      2.0 / 3.0 * g * std::sin(theta), r.travel * 1e3, r.travel / (2.0 * std::numbers::pi * radius / 72.0),
      s.dt, r.steps);
  EXPECT_NEAR(r.acceleration / expected, 1.0, 0.02);
}

}  // namespace
