// Verification of the normal contact against 2D Hertz theory (PHYSICS.md 7.6): two identical
// elastic disks in plane strain pressed together by a load P' per unit length. Expected:
// contact half-width b = sqrt(4 P' R* / (pi E*)) and peak pressure p0 = 2 P' / (pi b), with
// 1/R* = 2/R and 1/E* = 2 (1 - nu^2)/E. Each disk (R = 10 mm, E = 100 MPa, nu = 0.3) is meshed
// with 6-node composite triangles (Gmsh), fine (element size 0.15 mm, 13 boundary sub-edges across
// 2b) within 1.5 mm of the contact and coarse elsewhere; b / R = 0.05 (P' = 2157 N/m); E_p = 100 E
// for the comparison, and 10 E (the paper's ratio) to show the effect of the penalty. The load is
// a body force (proportional to the lumped masses) pushing each disk towards the other; the
// static state is found by dynamic relaxation (mass-proportional damping) with fictitious masses
// (the static solution does not depend on them), so that neither the finest elements nor the
// stiff penalty springs limit the time step. Measured from the nodal contact forces of one
// disk: P' (their sum), b = 2 sqrt(<x^2>) (the second moment of a Hertzian pressure is b^2/4)
// and the peak nodal pressure (force over the node's share of the boundary).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "gouge/contact/contact_law.hpp"
#include "gouge/contact/contact_model.hpp"
#include "gouge/mesh/gmsh_polygon.hpp"
#include "gouge/solver/stepper.hpp"
#include "gouge/solver/time_step.hpp"
#include "test_contact_support.hpp"

namespace {

using namespace gouge;

constexpr double radius = 10e-3, youngs = 1e8, poisson = 0.3, density = 1000.0;

// A disk centred at the origin, fine round angle -90 degrees (its bottom).
BodyMesh hertz_disk(double fine, double coarse, double zone) {
  const double beta = zone / radius;
  const double a0 = -0.5 * std::numbers::pi - beta, a1 = -0.5 * std::numbers::pi + beta,
               a2 = 0.5 * std::numbers::pi;
  auto at = [](double a) { return Vec2{radius * std::cos(a), radius * std::sin(a)}; };
  ArcPolygon p;
  p.segments.push_back({at(a0), fine, Vec2{}, false, "contact"});
  p.segments.push_back({at(a1), fine, Vec2{}, false, "side"});
  p.segments.push_back({at(a2), coarse, Vec2{}, false, "side"});
  GmshMeshOptions options;
  options.size_fields.push_back({{"contact"}, fine, coarse, zone, 8e-3});
  return mesh_arc_polygon_tri6(p, options);
}

struct HertzResult {
  double load = 0.0;        // measured P' (N/m)
  double half_width = 0.0;  // b from the second moment (m)
  double extent = 0.0;      // largest |x| of a loaded node (m)
  double peak = 0.0;        // largest nodal pressure (Pa)
  int loaded_nodes = 0;
  int steps = 0;
  double residual = 0.0;  // |sum of contact forces - P| / P at the end
};

HertzResult press(double penalty_factor) {
  contact_test::SerialScope serial;
  const double fine = 0.15e-3, coarse = 2e-3, zone = 1.5e-3;
  const double load_per_length = 2157.0;
  const BodyMesh disk = hertz_disk(fine, coarse, zone);
  Model model;
  model.materials.push_back(contact_test::elastic("disk", density, youngs, poisson, PlaneMode::plane_strain));
  const Index upper = model.mesh.add_body("upper", BodyKind::grain, 0, disk, {0.0, radius});
  const Index lower = model.mesh.add_body("lower", BodyKind::grain, 0,
                                          contact_test::rotated(disk, std::numbers::pi), {0.0, -radius});
  model.prepare();
  const double t = model.thickness, load = load_per_length * t;
  // Body forces P m_i / M towards the other disk.
  for (Index body : {upper, lower}) {
    const double total = model.body_mass(body);
    const Body& b = model.mesh.bodies[body];
    for (Index v = b.node_begin; v < b.node_end; ++v) {
      model.nodal_forces.push_back(
          {"body_force", {v}, Vec2{0.0, (body == upper ? -1.0 : 1.0) * load * model.mass[v] / total}});
    }
  }
  ContactParams params;
  params.penalty = penalty_factor * youngs;
  params.set_friction_all(0.0);
  // Fictitious masses (the static solution does not depend on them): dt is 4 x 0.3 x the smallest
  // element's limit; the elements below 4 x that limit get their density scaled up to reach it,
  // and every boundary node is made heavy enough for its contact springs at dt.
  const double dt = 4.0 * 0.3 * element_stable_time_step(model).dt;
  {
    const Material& m = model.materials[0];
    const double speed = dilatational_wave_speed(m);
    std::fill(model.mass.begin(), model.mass.end(), 0.0);
    for (Index e = 0; e < model.mesh.triangles.size(); ++e) {
      const Tri3& tri = model.mesh.triangles[e];
      const Vec2 p0 = model.mesh.reference(tri[0]), p1 = model.mesh.reference(tri[1]),
                 p2 = model.mesh.reference(tri[2]);
      const double area = signed_area(p0, p1, p2);
      const double longest =
          std::sqrt(std::max({dot(p1 - p0, p1 - p0), dot(p2 - p1, p2 - p1), dot(p0 - p2, p0 - p2)}));
      const double limit = 2.0 * area / longest / speed;
      const double scale = std::max(1.0, std::pow(dt / (0.3 * limit), 2));
      for (Index v : tri) model.mass[v] += scale * m.density * area * t / 3.0;
    }
    std::vector<double> k(model.mesh.node_count(), 0.0);
    for (const BoundaryEdge& e : model.mesh.boundary_edges) {
      const Tri3& tri = model.mesh.triangles[e.triangle];
      const double l = norm(model.mesh.reference(e.b) - model.mesh.reference(e.a));
      const double h = 2.0 *
                       signed_area(model.mesh.reference(tri[0]), model.mesh.reference(tri[1]),
                                   model.mesh.reference(tri[2])) /
                       l;
      k[e.a] += params.penalty * t * l / h;  // 2 roles x half of the edge's points
      k[e.b] += params.penalty * t * l / h;
    }
    for (Index v = 0; v < model.mesh.node_count(); ++v) {
      model.mass[v] = std::max(model.mass[v], k[v] * dt * dt / (4.0 * 0.25));
      model.inverse_mass[v] = 1.0 / model.mass[v];
    }
  }
  EXPECT_GE(contact_stable_time_step(model, params).dt, 1.9 * dt);

  State state = State::at_rest(model);
  ContactModel contact(model.mesh, t, params);
  Stepper stepper(model, state, dt);
  stepper.add_contributor(contact);
  // Damping near critical for the slowest mode (the disks' approach on the contact, about 2e4 1/s).
  stepper.set_mass_damping(3e4);
  HertzResult r;
  std::vector<double> fx(model.mesh.node_count()), fy(model.mesh.node_count());
  auto contact_forces = [&]() {
    std::fill(fx.begin(), fx.end(), 0.0);
    std::fill(fy.begin(), fy.end(), 0.0);
    contact.evaluate({state.x.data(), state.y.data(), state.vx.data(), state.vy.data(), fx.data(), fy.data()},
                     0.0);
  };
  for (int step = 0; step < 100000; ++step) {
    stepper.step();
    r.steps = step + 1;
    if (step % 500 == 499) {
      const double ke = stepper.kinetic_energy_half_step();
      double sum = 0.0;
      contact_forces();
      const Body& b = model.mesh.bodies[lower];
      for (Index v = b.node_begin; v < b.node_end; ++v) sum -= fy[v];
      r.residual = std::fabs(sum - load) / load;
      if (r.residual < 1e-3 && ke < 1e-10 * load * radius) break;
    }
  }
  contact_forces();
  // Nodal pressures on the lower disk's boundary near the contact.
  const Body& b = model.mesh.bodies[lower];
  std::vector<double> share(model.mesh.node_count(), 0.0);
  for (Index e = b.edge_begin; e < b.edge_end; ++e) {
    const BoundaryEdge& be = model.mesh.boundary_edges[e];
    const double l = std::hypot(state.x[be.b] - state.x[be.a], state.y[be.b] - state.y[be.a]);
    share[be.a] += 0.5 * l;
    share[be.b] += 0.5 * l;
  }
  double sum = 0.0, first = 0.0, second = 0.0;
  for (Index v = b.node_begin; v < b.node_end; ++v) {
    const double f = -fy[v];
    if (f == 0.0) continue;
    sum += f;
    first += f * state.x[v];
    second += f * state.x[v] * state.x[v];
    ++r.loaded_nodes;
    r.extent = std::max(r.extent, std::fabs(state.x[v]));
    if (share[v] > 0.0) r.peak = std::max(r.peak, f / (share[v] * t));
  }
  const double centre = first / sum;
  r.load = sum / t;
  r.half_width = 2.0 * std::sqrt(second / sum - centre * centre);
  std::printf("E_p = %g E: %d steps of %.3e s (residual %.1e), %d loaded nodes\n", penalty_factor, r.steps,
              dt, r.residual, r.loaded_nodes);
  return r;
}

TEST(ContactHertz, HalfWidthAndPeakPressureOfTwoDisks) {
  const double e_star = youngs / (2.0 * (1.0 - poisson * poisson));
  const double r_star = radius / 2.0;
  for (double factor : {100.0, 10.0}) {
    const HertzResult r = press(factor);
    const double b = std::sqrt(4.0 * r.load * r_star / (std::numbers::pi * e_star));
    const double p0 = 2.0 * r.load / (std::numbers::pi * b);
    std::printf(
        "E_p = %g E: P' = %.2f N/m (applied 2157); b = %.4f mm from the second moment (largest loaded |x| "
        "%.4f mm), Hertz %.4f mm (%+.2f %%); peak pressure %.4e Pa, Hertz p0 %.4e Pa (%+.2f %%)\n",
        factor, r.load, r.half_width * 1e3, r.extent * 1e3, b * 1e3, 100.0 * (r.half_width / b - 1.0), r.peak,
        p0, 100.0 * (r.peak / p0 - 1.0));
    EXPECT_NEAR(r.load / 2157.0, 1.0, 1e-3);
    if (factor >= 100.0) {  // the comparison of PHYSICS.md 7.6; E_p = 10 E shows the penalty's effect
      EXPECT_NEAR(r.half_width / b, 1.0, 0.10);
      EXPECT_NEAR(r.peak / p0, 1.0, 0.10);
    }
  }
}

}  // namespace
