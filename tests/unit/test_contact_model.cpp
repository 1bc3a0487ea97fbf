// Tests of the contact model (PHYSICS.md 4.2) on small configurations worked by hand: the normal
// and friction forces of one pair, exact conservation of linear and angular momentum by the force
// distribution, both roles evaluated once, friction history carried when a target point passes
// into the neighbouring element of the contactor body and dropped when contact ends, observers,
// restart, thread-count independence, and the contact stable time step.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <set>

#include "../verification/test_contact_support.hpp"
#include "gouge/contact/contact_model.hpp"
#include "gouge/core/rng.hpp"
#include "gouge/mesh/generators.hpp"
#include "gouge/solver/stepper.hpp"
#include "gouge/solver/time_step.hpp"

namespace {

using namespace gouge;

BodyMesh single_triangle(Vec2 a, Vec2 b, Vec2 c) {
  BodyMesh m;
  m.nodes = {a, b, c};
  m.tri3.push_back({0, 1, 2});
  return m;
}

struct Arrays {
  std::vector<double> x, y, vx, vy, fx, fy;
  explicit Arrays(const Mesh& mesh)
      : x(mesh.x0), y(mesh.y0), vx(x.size(), 0.0), vy(x.size(), 0.0), fx(x.size(), 0.0), fy(x.size(), 0.0) {}
  NodeView view() { return {x.data(), y.data(), vx.data(), vy.data(), fx.data(), fy.data()}; }
  void zero_forces() {
    std::fill(fx.begin(), fx.end(), 0.0);
    std::fill(fy.begin(), fy.end(), 0.0);
  }
};

// Target A, a triangle whose top edge (1.5, -0.9) -> (0.5, -0.9) lies 0.1 inside contactor B, a
// triangle with bottom edge y = -1 and height 2 onto it. Only A's top edge has points inside B
// (the points of B's edges and A's other edges are outside the other triangle).
Mesh hand_pair() {
  Mesh mesh;
  mesh.add_body("A", BodyKind::grain, 0, single_triangle({1.5, -0.9}, {0.5, -0.9}, {1.0, -2.0}));
  mesh.add_body("B", BodyKind::plate, 0, single_triangle({-1.0, -1.0}, {5.0, -1.0}, {2.0, 1.0}));
  mesh.finalize();
  return mesh;
}

TEST(ContactModel, NormalForceOfOnePairByHand) {
  const Mesh mesh = hand_pair();
  ContactParams p;
  p.penalty = 1e6;
  p.potential = ContactPotential::edge;  // G18's law as written (B has three boundary edges)
  p.set_friction_all(0.0);
  const double t = 0.01;
  ContactModel contact(mesh, t, p);
  Arrays a(mesh);
  contact.evaluate(a.view(), 1e-3);
  // Three points, each A = 1/3, h/H = 0.1/2 = 0.05: f_N = (1/3) 1e6 0.05 0.01 = 166.67 N along the
  // outward normal (0, -1) of B's bottom edge; energy per point (1/2) A E_p t H (h/H)^2 = 8.333 J.
  ASSERT_EQ(contact.active_point_count(), 3u);
  const double fn = 1.0 / 3.0 * 1e6 * 0.05 * t;
  for (const ContactPoint& c : contact.contact_points()) {
    EXPECT_NEAR(c.normal_force, fn, 1e-9);
    EXPECT_NEAR(c.normal.x, 0.0, 1e-15);
    EXPECT_NEAR(c.normal.y, -1.0, 1e-15);
    EXPECT_NEAR(c.lambda[2], 0.05, 1e-14);
  }
  EXPECT_NEAR(a.fx[0], 0.0, 1e-9);
  EXPECT_NEAR(a.fy[0], -1.5 * fn, 1e-9);  // node (1.5, -0.9): weights 5/6 + 1/2 + 1/6
  EXPECT_NEAR(a.fy[1], -1.5 * fn, 1e-9);
  EXPECT_NEAR(a.fy[2], 0.0, 1e-12);
  EXPECT_NEAR(a.fy[3] + a.fy[4] + a.fy[5], 3.0 * fn, 1e-9);
  EXPECT_NEAR(contact.potential_energy(), 3.0 * 0.5 / 3.0 * 1e6 * t * 2.0 * 0.05 * 0.05, 1e-9);
  EXPECT_EQ(contact.dissipated_last_step(), 0.0);
  std::printf("force on A: (%.6f, %.6f) N, expected (0, %.6f); penalty energy %.6f J, expected 25\n",
              a.fx[0] + a.fx[1] + a.fx[2], a.fy[0] + a.fy[1] + a.fy[2], -3.0 * fn,
              contact.potential_energy());
}

// The same pair (a grain into a plate) with E_p of the grain-plate pair set apart: force, energy and
// tangential spring follow the pair's value, by hand as above.
TEST(ContactModel, PairPenaltySetsTheForceOfItsPairOfKinds) {
  const Mesh mesh = hand_pair();
  ContactParams p;
  p.penalty = 1e6;
  p.potential = ContactPotential::edge;  // G18's law as written (B has three boundary edges)
  p.set_pair_penalty(BodyKind::grain, BodyKind::plate, 3e6);
  p.set_pair_penalty(BodyKind::grain, BodyKind::grain, 5e6);  // no such contact here
  p.set_friction_all(0.2);
  const double t = 0.01, dt = 0.1;
  ContactModel contact(mesh, t, p);
  Arrays a(mesh);
  for (Index v = 0; v < 3; ++v) a.vx[v] = 0.05;  // a slow slide: the tangential spring sticks
  contact.evaluate(a.view(), dt);
  ASSERT_EQ(contact.active_point_count(), 3u);
  const double fn = 1.0 / 3.0 * 3e6 * 0.05 * t;  // A E_p (h/H) t with E_p = 3e6
  const double kt = 1.0 / 3.0 * 3e6 * t / 6.0;   // A E_p t / l_c
  for (const ContactPoint& c : contact.contact_points()) {
    EXPECT_NEAR(c.normal_force, fn, 1e-9);
    EXPECT_NEAR(c.tangential_force, kt * 0.05 * dt, 1e-9);  // below the cap 0.2 f_N = 100 N
    EXPECT_NEAR(c.energy, 0.5 / 3.0 * 3e6 * t * 2.0 * 0.05 * 0.05, 1e-9);
  }
  EXPECT_NEAR(a.fy[0] + a.fy[1] + a.fy[2], -3.0 * fn, 1e-9);
  EXPECT_NEAR(contact.potential_energy(), 3.0 * 0.5 / 3.0 * 3e6 * t * 2.0 * 0.05 * 0.05, 1e-9);
}

TEST(ContactModel, SlidingFrictionOpposesTheSlipAtTheCap) {
  const Mesh mesh = hand_pair();
  ContactParams p;
  p.penalty = 1e6;
  p.potential = ContactPotential::edge;  // G18's law as written (B has three boundary edges)
  p.set_friction_all(0.2);
  const double t = 0.01, dt = 0.1;
  ContactModel contact(mesh, t, p);
  Arrays a(mesh);
  for (Index v = 0; v < 3; ++v) a.vx[v] = 1.0;  // A slides in +x relative to B
  contact.evaluate(a.view(), dt);
  // Trial force k_t d = (A E_p t / l_c) v dt = (1/3 1e6 0.01 / 6) 0.1 = 55.6 N > mu f_N = 33.3 N:
  // sliding at the cap, force -33.3 N x on every point, work f_T v_r dt = 3.33 J per point.
  const double fn = 1.0 / 3.0 * 1e6 * 0.05 * t;
  for (const ContactPoint& c : contact.contact_points()) EXPECT_NEAR(c.tangential_force, 0.2 * fn, 1e-9);
  EXPECT_NEAR(a.fx[0] + a.fx[1] + a.fx[2], -3.0 * 0.2 * fn, 1e-9);
  EXPECT_NEAR(a.fx[3] + a.fx[4] + a.fx[5], 3.0 * 0.2 * fn, 1e-9);
  // The work of a step is f (v^{n-1/2} + v^{n+1/2}) dt / 2: half now, half at the next call.
  EXPECT_NEAR(contact.dissipated_last_step(), 0.5 * 3.0 * 0.2 * fn * 1.0 * dt, 1e-9);
  a.zero_forces();
  contact.evaluate(a.view(), dt);
  EXPECT_NEAR(contact.dissipated_last_step(), 3.0 * 0.2 * fn * 1.0 * dt, 1e-9);
}

// Random overlapping triangles, random velocities, friction: the contact forces have zero
// resultant and zero moment about the origin (PHYSICS.md 4.2 item 6), to round-off.
// The work of the penalty force on a target point taken round a closed path through a contactor
// triangle whose heights differ (4 over its left edge, 1 over its bottom edge): in over the bottom
// edge to a depth lambda* = y, across to the left, out over the left edge. With
// contact.potential = "edge" (G18) the energy's height changes from 1 to 4 where the contacting
// edge changes (on the line y = x/4, at lambda*), so the point gains (1/2) A E_p t lambda*^2 (4 - 1)
// per round; with "triangle" the energy is continuous and the round's work is zero (both to the
// quadrature's error of the path's steps).
double closed_path_work(ContactPotential potential, double& expected_edge) {
  Mesh mesh;
  const double r = 2e-3;  // a small target triangle: its points all go round nearly the same path
  mesh.add_body("A", BodyKind::grain, 0, single_triangle({1.0, -0.05}, {1.0 + r, -0.05}, {1.0, -0.05 + r}));
  mesh.add_body("B", BodyKind::plate, 0, single_triangle({0.0, 0.0}, {4.0, 0.0}, {0.0, 1.0}));
  mesh.finalize();
  ContactParams p;
  p.penalty = 1e6;
  p.points_per_edge = 1;
  p.set_friction_all(0.0);
  p.potential = potential;
  const double t = 0.01;
  ContactModel contact(mesh, t, p);
  Arrays a(mesh);
  const std::vector<Vec2> corners = {{0.0, 0.0}, {0.0, 0.2}, {-1.05, 0.2}, {-1.05, 0.0}, {0.0, 0.0}};
  // Points of A's edges and their tributary lengths at the start (A moves rigidly).
  expected_edge = 0.0;
  for (Index e = mesh.bodies[0].edge_begin; e < mesh.bodies[0].edge_end; ++e) {
    const BoundaryEdge& be = mesh.boundary_edges[e];
    const Vec2 mid = 0.5 * (mesh.reference(be.a) + mesh.reference(be.b));
    const double lambda_star = mid.y + 0.2;  // its depth on the path's top leg
    expected_edge += 0.5 * norm(mesh.reference(be.b) - mesh.reference(be.a)) * p.penalty * t * lambda_star *
                     lambda_star * (4.0 - 1.0);
  }
  auto force_on_a = [&](Vec2 shift) {
    for (Index v = 0; v < 3; ++v) {
      a.x[v] = mesh.x0[v] + shift.x;
      a.y[v] = mesh.y0[v] + shift.y;
    }
    a.zero_forces();
    contact.evaluate(a.view(), 1e-3);
    return Vec2{a.fx[0] + a.fx[1] + a.fx[2], a.fy[0] + a.fy[1] + a.fy[2]};
  };
  double work = 0.0;
  const int steps = 20000;  // per leg
  Vec2 f = force_on_a(corners[0]);
  for (std::size_t leg = 0; leg + 1 < corners.size(); ++leg) {
    for (int k = 1; k <= steps; ++k) {
      const Vec2 from =
          corners[leg] + (static_cast<double>(k - 1) / steps) * (corners[leg + 1] - corners[leg]);
      const Vec2 to = corners[leg] + (static_cast<double>(k) / steps) * (corners[leg + 1] - corners[leg]);
      const Vec2 g = force_on_a(to);
      work += 0.5 * dot(f + g, to - from);  // trapezoidal rule
      f = g;
    }
  }
  return work;
}

TEST(ContactModel, TrianglePotentialDoesNoWorkRoundAClosedPath) {
  double expected = 0.0;
  const double edge = closed_path_work(ContactPotential::edge, expected);
  const double triangle = closed_path_work(ContactPotential::triangle, expected);
  std::printf("work round the path: edge %.6e J (by hand %.6e J), triangle %.3e J\n", edge, expected,
              triangle);
  EXPECT_NEAR(edge, expected, 2e-3 * expected);
  EXPECT_LT(std::abs(triangle), 2e-3 * expected);
}

// A shallow contact, a triangle pressed 0.01 into the bottom edge of a meshed block (contactor
// triangles with one boundary edge): "triangle" gives G18's force and energy, to rounding.
TEST(ContactModel, TrianglePotentialIsG18sForShallowContacts) {
  Mesh mesh;
  mesh.add_body("A", BodyKind::grain, 0, single_triangle({1.45, 0.01}, {1.2, 0.01}, {1.325, -0.4}));
  mesh.add_body("B", BodyKind::plate, 0, rectangle_tri3(4.0, 2.0, 4, 2));
  mesh.finalize();
  std::vector<double> fy[2];
  double energy[2] = {0.0, 0.0};
  for (int k = 0; k < 2; ++k) {
    ContactParams p;
    p.penalty = 1e6;
    p.set_friction_all(0.0);
    p.potential = k == 0 ? ContactPotential::edge : ContactPotential::triangle;
    ContactModel contact(mesh, 0.01, p);
    Arrays a(mesh);
    contact.evaluate(a.view(), 1e-3);
    ASSERT_EQ(contact.active_point_count(), 3u);
    fy[k] = a.fy;
    energy[k] = contact.potential_energy();
  }
  for (std::size_t v = 0; v < fy[0].size(); ++v)
    EXPECT_NEAR(fy[1][v], fy[0][v], 1e-12 * std::abs(fy[0][v]) + 1e-15);
  EXPECT_NEAR(energy[1], energy[0], 1e-12 * energy[0]);
  EXPECT_GT(energy[0], 0.0);
}

TEST(ContactModel, ForcesConserveLinearAndAngularMomentum) {
  int tested = 0;
  double worst_force = 0.0, worst_moment = 0.0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    Rng rng(seed);
    auto random_triangle = [&](Vec2 centre) {
      std::array<Vec2, 3> v;
      for (int k = 0; k < 3; ++k) {
        const double ang = 2.0 * std::numbers::pi * (k + rng.uniform(-0.3, 0.3)) / 3.0;
        const double r = 1e-3 * rng.uniform(0.4, 1.0);
        v[k] = centre + Vec2{r * std::cos(ang), r * std::sin(ang)};
      }
      return single_triangle(v[0], v[1], v[2]);
    };
    Mesh mesh;
    mesh.add_body("A", BodyKind::grain, 0, random_triangle({0.0, 0.0}));
    mesh.add_body("B", BodyKind::grain, 0,
                  random_triangle({rng.uniform(-1e-3, 1e-3), rng.uniform(-1e-3, 1e-3)}));
    mesh.finalize();
    ContactParams p;
    p.set_friction_all(0.5);
    ContactModel contact(mesh, 1e-3, p);
    Arrays a(mesh);
    for (std::size_t v = 0; v < a.vx.size(); ++v) {
      a.vx[v] = rng.uniform(-1.0, 1.0);
      a.vy[v] = rng.uniform(-1.0, 1.0);
    }
    contact.evaluate(a.view(), 1e-7);
    contact.evaluate(a.view(), 1e-7);  // second step: friction from a non-zero history
    if (contact.active_point_count() == 0) continue;
    ++tested;
    Vec2 f;
    double moment = 0.0, scale = 0.0;
    for (std::size_t v = 0; v < a.x.size(); ++v) {
      f += Vec2{a.fx[v], a.fy[v]};
      moment += cross({a.x[v], a.y[v]}, {a.fx[v], a.fy[v]});
      scale += std::hypot(a.fx[v], a.fy[v]);
    }
    worst_force = std::max(worst_force, norm(f) / scale);
    worst_moment = std::max(worst_moment, std::fabs(moment) / (scale * 1e-3));
  }
  EXPECT_GT(tested, 50);
  EXPECT_LT(worst_force, 1e-14);
  EXPECT_LT(worst_moment, 1e-13);
  std::printf("%d overlapping pairs: |sum F| / sum |F| <= %.2e, |sum x x F| / (sum |F| 1 mm) <= %.2e\n",
              tested, worst_force, worst_moment);
}

// Each pair is evaluated in both roles exactly once: two identical squares overlapping
// symmetrically give equal point counts and equal normal forces in the two roles.
TEST(ContactModel, BothRolesAreEvaluatedOnce) {
  Mesh mesh;
  mesh.add_body("A", BodyKind::grain, 0, rectangle_tri3(1.0, 1.0, 1, 1));
  mesh.add_body("B", BodyKind::grain, 0, rectangle_tri3(1.0, 1.0, 1, 1), {0.0, 0.99});
  mesh.finalize();
  ContactParams p;
  p.penalty = 1e6;
  ContactModel contact(mesh, 1.0, p);
  Arrays a(mesh);
  contact.evaluate(a.view(), 1e-3);
  double role_a = 0.0, role_b = 0.0;
  int points_a = 0, points_b = 0;
  for (const ContactPoint& c : contact.contact_points()) {
    if (mesh.node_body[c.a] == 0) {
      role_a += c.normal_force;
      ++points_a;
    } else {
      role_b += c.normal_force;
      ++points_b;
    }
  }
  EXPECT_EQ(points_a, 3);  // the top edge of A inside B
  EXPECT_EQ(points_b, 3);  // the bottom edge of B inside A
  EXPECT_NEAR(role_a, role_b, 1e-9 * role_a);
  // Overlap 0.01 of height 1 (the triangle owning each edge): f = 1 * 1e6 * 0.01 per role.
  EXPECT_NEAR(role_a + role_b, 2.0 * 1e6 * 0.01, 1e-6);
}

// A target point that has built up a tangential slip keeps it when it passes into the next
// element of the contactor body: after one step of relative velocity the point is carried along
// the surface of a strip of elements (positions moved, velocities zero, so no new slip) and its
// tangential force stays k_t d. The history is dropped when the point leaves the body.
TEST(ContactModel, HistoryIsCarriedIntoTheNeighbouringElementOfTheContactorBody) {
  Mesh mesh;
  // Contactor: a 4 x 1 strip of 8 triangles with its top at y = 0; target: a small triangle whose
  // bottom edge, 0.1 long, lies 1e-4 below the top of the strip.
  mesh.add_body("strip", BodyKind::plate, 0, rectangle_tri3(4.0, 1.0, 4, 1), {0.0, -1.0});
  // Its point, at x = 0.353 + 0.01 k, passes the strip's surface nodes (x = 1, 2) 3e-3 away, outside
  // the region of about one penetration depth round a node where the containing element's
  // smallest coordinate is that of an interior edge and the normal force (and friction cap) dips.
  mesh.add_body("slider", BodyKind::block, 0, single_triangle({0.303, -1e-4}, {0.403, -1e-4}, {0.353, 0.1}));
  mesh.finalize();
  ContactParams p;
  p.penalty = 1e6;
  p.points_per_edge = 1;
  p.set_friction_all(10.0);
  ContactModel contact(mesh, 1.0, p);
  Arrays a(mesh);
  const Index slider = mesh.bodies[1].node_begin;
  auto own_point = [&]() -> std::optional<ContactPoint> {
    for (const ContactPoint& c : contact.contact_points()) {
      if (mesh.node_body[c.a] == 1) return c;
    }
    return std::nullopt;
  };
  // k_t = A E_p t / l_c with A = 0.1 and l_c = 1 (the strip's top edges); one step of v dt = 1e-4
  // gives f_T = 10 N, below the cap mu f_N = 10 * (0.1 * 1e6 * 1e-4) = 100 N.
  const double kt = 0.1 * 1e6 / 1.0, slip = 1e-4;
  for (Index k = 0; k < 3; ++k) a.vx[slider + k] = 1.0;
  contact.evaluate(a.view(), 1e-4);
  ASSERT_TRUE(own_point());
  EXPECT_NEAR(own_point()->force.x, -kt * slip, 1e-9);
  for (Index k = 0; k < 3; ++k) a.vx[slider + k] = 0.0;
  std::set<Index> contactors;
  double worst = 0.0;
  for (int step = 0; step < 250; ++step) {
    for (Index k = 0; k < 3; ++k) a.x[slider + k] += 0.01;
    a.zero_forces();
    contact.evaluate(a.view(), 1e-4);
    const auto own = own_point();
    ASSERT_TRUE(own) << "step " << step;
    contactors.insert(own->contactor);
    worst = std::max(worst, std::fabs(own->force.x + kt * slip));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GE(contactors.size(), 3u);  // crossed into at least two neighbouring elements
  // Lift the slider off: contact ends and the history is dropped; back in contact it starts at 0.
  for (Index k = 0; k < 3; ++k) a.y[slider + k] += 2e-4;
  contact.evaluate(a.view(), 1e-4);
  EXPECT_EQ(contact.active_point_count(), 0u);
  for (Index k = 0; k < 3; ++k) a.y[slider + k] -= 2e-4;
  contact.evaluate(a.view(), 1e-4);
  ASSERT_TRUE(own_point());
  EXPECT_EQ(own_point()->tangential_force, 0.0);
  std::printf("slip carried over %zu contactor elements: |f_T - k_t d| <= %.2e N (k_t d = %.1f N)\n",
              contactors.size(), worst, kt * slip);
}

TEST(ContactModel, ObserversSumTheForcesPerBodyPairAndKindPair) {
  const Mesh mesh = hand_pair();
  ContactParams p;
  p.penalty = 1e6;
  ContactModel contact(mesh, 0.01, p);
  Arrays a(mesh);
  contact.evaluate(a.view(), 1e-3);
  const std::vector<BodyPairForce> pairs = contact.body_pair_forces();
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].body_a, 0u);
  EXPECT_EQ(pairs[0].body_b, 1u);
  EXPECT_EQ(pairs[0].points, 3u);
  const double fa = a.fy[0] + a.fy[1] + a.fy[2];
  EXPECT_NEAR(pairs[0].force.y, fa, 1e-9);
  const KindPairForces k = contact.kind_pair_forces();
  const int grain = static_cast<int>(BodyKind::grain), plate = static_cast<int>(BodyKind::plate);
  EXPECT_NEAR(k.force[grain][plate].y, fa, 1e-9);
  EXPECT_NEAR(k.force[plate][grain].y, -fa, 1e-9);
  EXPECT_EQ(k.points[grain][plate], 3u);
  EXPECT_EQ(k.points[plate][grain], 3u);
  EXPECT_NEAR(contact.force_on_body(1, BodyKind::grain).y, -fa, 1e-9);
  EXPECT_NEAR(contact.force_on_body(0, BodyKind::plate).y, fa, 1e-9);
  EXPECT_EQ(contact.force_on_body(0, BodyKind::grain).y, 0.0);
}

// A 7 x 7 block of grains (588 contact triangles, enough for the parallel loops) implodes with
// a swirl and collides with friction; every node position after 400 steps is bitwise the same at 1
// and 2 threads, and after a save/restore of the contact model at step 200.
struct Collision {
  Model model;
  State state;
  ContactParams params;
  Collision() {
    model.materials.push_back(contact_test::elastic("grain", 1150.0, 0.4e9, 0.4));
    const double pitch = 1.565e-3, rate = 1000.0;
    for (int i = 0; i < 7; ++i) {
      for (int j = 0; j < 7; ++j) {
        // Alternate orientations put vertices against edges.
        model.mesh.add_body(
            fmt::format("g{}", 7 * i + j), BodyKind::grain, 0,
            contact_test::rotated(grain_12gon(1.6e-3), (i + j) % 2 ? std::numbers::pi / 12 : 0.0),
            {pitch * i, pitch * j});
      }
    }
    model.prepare();
    state = State::at_rest(model);
    const double c = 3.0 * pitch;
    for (Index v = 0; v < model.mesh.node_count(); ++v) {
      state.vx[v] = -rate * (state.x[v] - c) + 0.3 * rate * (state.y[v] - c);
      state.vy[v] = -rate * (state.y[v] - c);
    }
    params.set_friction_all(0.3);
  }
};

std::vector<double> run_collision(int threads, int steps, bool restart, std::vector<double> shares = {}) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  Collision c;
  auto contact = std::make_unique<ContactModel>(c.model.mesh, c.model.thickness, c.params);
  if (!shares.empty()) contact->set_part_shares(shares);
  Stepper stepper(c.model, c.state, 2e-8);
  stepper.add_contributor(*contact);
  std::size_t most = 0;
  for (int s = 0; s < steps; ++s) {
    most = std::max(most, contact->active_point_count());
    if (restart && s == steps / 2) {
      Blob blob;
      contact->save(blob);
      contact = std::make_unique<ContactModel>(c.model.mesh, c.model.thickness, c.params);
      contact->restore(blob);
      Stepper fresh(c.model, c.state, 2e-8);
      fresh.add_contributor(*contact);
      for (int r = s; r < steps; ++r) fresh.step();
      break;
    }
    stepper.step();
  }
  omp_set_num_threads(saved);
  std::vector<double> out(c.state.x);
  out.insert(out.end(), c.state.y.begin(), c.state.y.end());
  out.push_back(static_cast<double>(most));
  return out;
}

TEST(ContactModel, ResultsDoNotDependOnTheNumberOfThreads) {
  const std::vector<double> one = run_collision(1, 400, false);
  const std::vector<double> two = run_collision(2, 400, false);
  EXPECT_GT(one.back(), 100.0);  // the grains came into contact
  ASSERT_EQ(one.size(), two.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < one.size(); ++i) differ += one[i] != two[i];
  EXPECT_EQ(differ, 0u) << "positions differ between 1 and 2 threads";
  std::printf("up to %.0f active points; %zu of %zu values differ between 1 and 2 threads\n", one.back(),
              differ, one.size());
}

// The narrow phase's split among the threads (balanced by measured speed in a run) moves only work
// between them: skewed and three-way splits give the one-thread positions bit for bit.
TEST(ContactModel, ResultsDoNotDependOnHowTheTargetsAreSplitAmongTheThreads) {
  const std::vector<double> one = run_collision(1, 400, false);
  for (const std::vector<double>& shares :
       {std::vector<double>{0.1, 0.9}, std::vector<double>{0.9, 0.1}, std::vector<double>{1.0, 3.0, 0.5}}) {
    const std::vector<double> split = run_collision(static_cast<int>(shares.size()), 400, false, shares);
    ASSERT_EQ(one.size(), split.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < one.size(); ++i) differ += one[i] != split[i];
    EXPECT_EQ(differ, 0u) << shares.size() << " threads, first share " << shares[0];
  }
}

// The role filter keeps every role that can give a contact before the next build, and the
// candidates skipped for their gap (farther than the two bodies' largest moves since the build)
// give none either: with the grains moved from where the pairs were built by up to just under
// skin/2, neighbouring grains moving in opposite directions so that they close in by the sum of
// their moves, or one grain by 0.8 skin and the others by less than 0.2 skin (no rebuild in
// either case), the contacts found are those of a model with a skin of a whole grain diameter
// (nearly every neighbouring triangle a candidate) built at the moved positions: the same points
// in the same contactors with the same normal forces, bit for bit.
TEST(ContactModel, RoleFilterKeepsEveryContactUntilTheNextBuild) {
  Collision c;
  {
    ContactModel contact(c.model.mesh, c.model.thickness, c.params);
    Stepper stepper(c.model, c.state, 2e-8);
    stepper.add_contributor(contact);
    for (int s = 0; s < 300; ++s) stepper.step();  // a packing with many contacts
  }
  ContactParams wide = c.params;
  wide.skin = 1.6e-3;
  Rng rng(11);
  std::size_t compared = 0;
  for (int trial = 0; trial < 15; ++trial) {
    Arrays a(c.model.mesh);
    a.x = c.state.x;
    a.y = c.state.y;
    ContactModel filtered(c.model.mesh, c.model.thickness, c.params);
    filtered.evaluate(a.view(), 2e-8);                // built here
    const double fraction[] = {0.499999, 0.2, 0.05};  // of the skin
    const double reach = fraction[trial % 3] * filtered.skin();
    // Grains of the 7 x 7 block in a checkerboard, the two colours moving in opposite directions
    // by `reach`; in the second half of the trials each grain by its own fraction of it, some not
    // at all (the gap test then takes each body's own move).
    const double angle = rng.uniform(0.0, 2.0 * std::numbers::pi);
    std::vector<double> scale(c.model.mesh.bodies.size(), 1.0);
    if (trial >= 6) {
      for (double& f : scale) f = rng.uniform(0.0, 1.0) < 0.3 ? 0.0 : rng.uniform(0.0, 1.0);
    }
    if (trial >= 12) {  // the centre grain (3, 3) by 0.8 skin, the others by up to 0.199 skin
      for (double& f : scale) f = rng.uniform(0.0, 0.199) * filtered.skin() / reach;
      scale[24] = 0.8 * filtered.skin() / reach;
    }
    for (std::size_t v = 0; v < a.x.size(); ++v) {
      const Index body = c.model.mesh.node_body[v];
      const double sign = (body / 7 + body % 7) % 2 ? 1.0 : -1.0;
      a.x[v] += sign * scale[body] * reach * std::cos(angle);
      a.y[v] += sign * scale[body] * reach * std::sin(angle);
    }
    a.zero_forces();
    filtered.evaluate(a.view(), 2e-8);
    ASSERT_EQ(filtered.rebuilds(), 1u);
    ContactModel reference(c.model.mesh, c.model.thickness, wide);
    reference.evaluate(a.view(), 2e-8);
    EXPECT_GT(reference.candidate_count(), 2 * filtered.candidate_count());
    const std::vector<ContactPoint> got = filtered.contact_points(), want = reference.contact_points();
    ASSERT_EQ(got.size(), want.size()) << "trial " << trial;
    for (std::size_t k = 0; k < got.size(); ++k) {
      EXPECT_EQ(got[k].target, want[k].target);
      EXPECT_EQ(got[k].contactor, want[k].contactor);
      EXPECT_EQ(got[k].s, want[k].s);
      EXPECT_EQ(got[k].lambda, want[k].lambda);
      EXPECT_EQ(got[k].normal_force, want[k].normal_force);
    }
    compared += got.size();
  }
  EXPECT_GT(compared, 600u);
  std::printf("%zu contact points compared in 15 perturbed packings\n", compared);
}

TEST(ContactModel, SetPartSharesRejectsNonPositiveShares) {
  Collision c;
  ContactModel contact(c.model.mesh, c.model.thickness, c.params);
  EXPECT_THROW(contact.set_part_shares({0.5, 0.0}), gouge::Error);
  EXPECT_THROW(contact.set_part_shares({-1.0, 2.0}), gouge::Error);
}

// The parts' chain of ContactModel::evaluate_checked, simulated: part k's narrow phase takes
// c[k] x[k] s from the start, its adding d[k] x[k] s from when both it and part k - 1 are done.
// Returns the time the last part is done and each part's wait before its adding.
double chain_finish(const std::vector<double>& c, const std::vector<double>& d, const std::vector<double>& x,
                    std::vector<double>* waits = nullptr) {
  double done = 0.0;
  if (waits) waits->clear();
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double narrow = c[k] * x[k];
    if (waits) waits->push_back(std::max(0.0, done - narrow));
    done = std::max(done, narrow) + d[k] * x[k];
  }
  return done;
}

using V = std::vector<double>;

TEST(ChainPartShares, TwoEqualPartsBySpeedAndAddingTime) {
  // Equal speeds, adding a tenth of the narrow time: part 1 gets 1.1 times part 0's candidates
  // (hand calculation: x1 / x0 = 1 + d/c), so that its narrow phase ends as part 0 has added.
  const std::vector<double> s = gouge::chain_part_shares(V{2.0, 2.0}, V{0.2, 0.2}, V{1000.0, 1000.0});
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(s[0], 1.0 / 2.1, 1e-15);
  EXPECT_NEAR(s[1], 1.1 / 2.1, 1e-15);
  // Without adding time: equal narrow times, i.e. shares in proportion to the speeds.
  const std::vector<double> t = gouge::chain_part_shares(V{1.0, 3.0}, V{0.0, 0.0}, V{300.0, 300.0});
  ASSERT_EQ(t.size(), 2u);
  EXPECT_NEAR(t[0], 0.75, 1e-15);
  EXPECT_NEAR(t[1], 0.25, 1e-15);
}

TEST(ChainPartShares, NoPartWaitsAndNoOtherSplitFinishesSooner) {
  gouge::Rng rng(17);
  for (int trial = 0; trial < 50; ++trial) {
    const std::size_t np = 2 + rng.below(4);
    std::vector<double> c(np), d(np), narrow(np), add(np), measured(np);
    for (std::size_t k = 0; k < np; ++k) {
      // Speeds within a factor 2 (the split's clamp), adding up to 30 % of the narrow time: a
      // later part's adding is then always faster than an earlier one's narrow phase, where the
      // split without waits is the fastest (chain_part_shares).
      c[k] = rng.uniform(0.7, 1.4);         // s per candidate
      d[k] = c[k] * rng.uniform(0.0, 0.3);  // adding
      measured[k] = rng.uniform(100.0, 1000.0);
      narrow[k] = c[k] * measured[k];
      add[k] = d[k] * measured[k];
    }
    const std::vector<double> s = gouge::chain_part_shares(narrow, add, measured);
    ASSERT_EQ(s.size(), np);
    std::vector<double> waits;
    const double best = chain_finish(c, d, s, &waits);
    for (std::size_t k = 1; k < np; ++k) EXPECT_LT(waits[k], 1e-12 * best) << "part " << k;
    // Moving 1 % of the candidates between any two parts finishes no sooner.
    for (std::size_t a = 0; a < np; ++a) {
      for (std::size_t b = 0; b < np; ++b) {
        if (a == b) continue;
        std::vector<double> moved = s;
        moved[a] -= 0.01 * s[a];
        moved[b] += 0.01 * s[a];
        EXPECT_GE(chain_finish(c, d, moved), best * (1.0 - 1e-12)) << a << " -> " << b;
      }
    }
  }
}

TEST(ChainPartShares, RejectsTimingsThatMeanNothing) {
  EXPECT_TRUE(gouge::chain_part_shares(V{1.0, 0.0}, V{0.1, 0.1}, V{10.0, 10.0}).empty());
  EXPECT_TRUE(gouge::chain_part_shares(V{1.0, 1.0}, V{-0.1, 0.1}, V{10.0, 10.0}).empty());
  EXPECT_TRUE(gouge::chain_part_shares(V{1.0, INFINITY}, V{0.1, 0.1}, V{10.0, 10.0}).empty());
  EXPECT_TRUE(gouge::chain_part_shares(V{1.0, 1.0}, V{0.1, 0.1}, V{10.0, 0.0}).empty());
  EXPECT_TRUE(gouge::chain_part_shares(V{1.0}, V{0.1, 0.1}, V{10.0}).empty());
  EXPECT_TRUE(gouge::chain_part_shares(V{}, V{}, V{}).empty());
}

TEST(ContactModel, RestartGivesTheSameResult) {
  const std::vector<double> straight = run_collision(1, 400, false);
  const std::vector<double> restarted = run_collision(1, 400, true);
  ASSERT_EQ(straight.size(), restarted.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i + 1 < straight.size(); ++i) differ += straight[i] != restarted[i];
  EXPECT_EQ(differ, 0u);
}

TEST(ContactModel, RestoreRejectsAHistoryOfAnotherModel) {
  const Mesh mesh = hand_pair();
  ContactModel contact(mesh, 0.01, ContactParams{});
  Blob blob;
  contact.save(blob);
  ContactParams other;
  other.points_per_edge = 4;
  ContactModel different(mesh, 0.01, other);
  EXPECT_THROW(different.restore(blob), Error);
}

// The pairs are rebuilt when the largest move of one body's nodes plus the largest of the other
// body's exceeds the skin (each body's largest node move, not all of them).
TEST(ContactModel, SkinRebuildsOnlyWhenTwoBodiesMovedTheSkin) {
  const Mesh mesh = hand_pair();
  ContactParams p;
  p.skin = 0.2;
  ContactModel contact(mesh, 0.01, p);
  EXPECT_EQ(contact.skin(), 0.2);
  Arrays a(mesh);
  contact.evaluate(a.view(), 1e-3);
  EXPECT_EQ(contact.rebuilds(), 1u);
  a.x[0] += 0.15;  // body A, node 0: more than skin/2, but B has not moved
  a.x[1] += 0.05;
  contact.evaluate(a.view(), 1e-3);
  EXPECT_EQ(contact.rebuilds(), 1u);
  a.y[3] -= 0.049;  // body B, node 3: 0.15 + 0.049 < 0.2
  contact.evaluate(a.view(), 1e-3);
  EXPECT_EQ(contact.rebuilds(), 1u);
  a.y[4] -= 0.051;  // body B, node 4: 0.15 + 0.051 > 0.2
  contact.evaluate(a.view(), 1e-3);
  EXPECT_EQ(contact.rebuilds(), 2u);
  // The automatic skin: 0.1 x the mean boundary-edge length.
  ContactModel automatic(mesh, 0.01, ContactParams{});
  double length = 0.0;
  for (const BoundaryEdge& e : mesh.boundary_edges) length += norm(mesh.reference(e.b) - mesh.reference(e.a));
  EXPECT_NEAR(automatic.skin(), 0.1 * length / 6.0, 1e-15);
}

// The automatic skin adapts to the rebuilds it causes: a node ringing with an amplitude of 2.5 times
// the base skin (0.1 x the mean boundary-edge length) rebuilds the pairs every time it swings; the
// skin is widened by 1.25 at each rebuild that comes less than 250 evaluations after the one before,
// up to 3 times the base, where the ringing no longer rebuilds. After more than 1,000 evaluations
// without a rebuild the next rebuild narrows it by 1.25; after 1,000 or fewer it does not. The
// forces are those of a fixed skin at every evaluation, bit for bit, and a checkpoint carries the
// skin and the last build over.
TEST(ContactModel, AutomaticSkinWidensWhileRebuildsComeQuickly) {
  const Mesh mesh = hand_pair();
  ContactParams fixed_params;
  ContactModel automatic(mesh, 0.01, ContactParams{});
  const double base = automatic.skin();
  fixed_params.skin = base;
  ContactModel fixed(mesh, 0.01, fixed_params);
  Arrays a(mesh), b(mesh);
  const double x2 = a.x[2];
  std::unique_ptr<ContactModel> resumed;
  Arrays c(mesh);
  auto swing = [&](int e) {
    // Node 2 of A (the vertex away from B) swings by 2.5 base skins every 10 evaluations.
    const double x = (e / 10) % 2 == 0 ? x2 : x2 + 2.5 * base;
    a.x[2] = b.x[2] = c.x[2] = x;
  };
  std::vector<double> skins;
  for (int e = 0; e < 400; ++e) {
    swing(e);
    a.zero_forces();
    b.zero_forces();
    automatic.evaluate(a.view(), 1e-3);
    fixed.evaluate(b.view(), 1e-3);
    ASSERT_EQ(a.fx, b.fx) << "evaluation " << e;
    ASSERT_EQ(a.fy, b.fy) << "evaluation " << e;
    if (skins.empty() || automatic.skin() != skins.back()) skins.push_back(automatic.skin());
    if (e == 35) {  // a checkpoint while the skin is still being widened
      Blob blob;
      automatic.save(blob);
      resumed = std::make_unique<ContactModel>(mesh, 0.01, ContactParams{});
      resumed->restore(blob);
      c.x = a.x;
      c.y = a.y;
      EXPECT_EQ(resumed->skin(), automatic.skin());
      EXPECT_GT(resumed->skin(), base);
    }
    if (e > 35) {
      c.zero_forces();
      resumed->evaluate(c.view(), 1e-3);
      ASSERT_EQ(c.fx, a.fx) << "evaluation " << e;
      ASSERT_EQ(resumed->skin(), automatic.skin()) << "evaluation " << e;
      ASSERT_EQ(resumed->rebuilds(), automatic.rebuilds()) << "evaluation " << e;
    }
  }
  // 1, 1.25, 1.5625, 1.953, 2.441, then the cap 3 (x base).
  ASSERT_EQ(skins.size(), 6u);
  for (std::size_t k = 1; k < 5; ++k) EXPECT_DOUBLE_EQ(skins[k], 1.25 * skins[k - 1]);
  EXPECT_DOUBLE_EQ(skins.back(), 3.0 * base);
  EXPECT_EQ(automatic.rebuilds(), 6u);  // the first build and one per widening
  EXPECT_EQ(fixed.rebuilds(), 40u);     // every swing
  // A quiet spell of more than 1,000 evaluations, then a move of over 3 base skins: the rebuild that
  // follows narrows the skin.
  a.x[2] = x2;
  for (int e = 0; e < 1001; ++e) automatic.evaluate(a.view(), 1e-3);
  EXPECT_EQ(automatic.rebuilds(), 6u);
  a.x[2] = x2 - 3.5 * base;  // 3.5 base skins from x2, 6 from the other end of the swing
  automatic.evaluate(a.view(), 1e-3);
  EXPECT_EQ(automatic.rebuilds(), 7u);
  EXPECT_DOUBLE_EQ(automatic.skin(), 3.0 * base / 1.25);
  // A rebuild 1,000 evaluations or fewer after the one before keeps the skin (250 to 1,000).
  for (int e = 0; e < 999; ++e) automatic.evaluate(a.view(), 1e-3);
  a.x[2] = x2;  // 3.5 base skins back, more than the narrowed skin of 2.4 base skins
  automatic.evaluate(a.view(), 1e-3);
  EXPECT_EQ(automatic.rebuilds(), 8u);
  EXPECT_DOUBLE_EQ(automatic.skin(), 3.0 * base / 1.25);
  // A fixed skin never changes. Pairs saved with a skin outside the automatic range (or another
  // fixed skin) are rebuilt at the next evaluation, with the same forces.
  EXPECT_EQ(fixed.skin(), base);
  Blob blob;
  automatic.save(blob);
  blob.doubles["contact_skin"] = {3.5 * base};
  ContactModel other(mesh, 0.01, ContactParams{});
  other.restore(blob);
  EXPECT_EQ(other.skin(), base);
  const std::uint64_t saved_rebuilds = other.rebuilds();
  Arrays d(mesh);
  d.x = a.x;
  a.zero_forces();
  automatic.evaluate(a.view(), 1e-3);
  other.evaluate(d.view(), 1e-3);
  EXPECT_EQ(other.rebuilds(), saved_rebuilds + 1);
  EXPECT_EQ(d.fx, a.fx);
  EXPECT_EQ(d.fy, a.fy);
  ContactModel refixed(mesh, 0.01, fixed_params);
  refixed.restore(blob);
  EXPECT_EQ(refixed.skin(), base);
  Blob from_automatic;
  automatic.save(from_automatic);  // skin 2.4 base
  refixed.restore(from_automatic);
  EXPECT_EQ(refixed.skin(), base);
}

// The paper's grain (PHYSICS.md section 0): a boundary node of about 3e-8 kg on springs of about
// 2 E_p t gives a contact limit of about 1.3e-7 s, below the element limit.
// The exact skin check at every evaluation, as ContactModel::evaluate does it, for comparison
// with the Stepper path (add_forces and after_update), which skips the check while the bound on
// the nodes' moves stays under half the skin.
class CheckEveryStep final : public ForceContributor {
 public:
  explicit CheckEveryStep(ContactModel& c) : c_(c) {}
  void add_forces(const State& /*state*/, const NodeView& view, double dt) override { c_.evaluate(view, dt); }
  double potential_energy() const override { return c_.potential_energy(); }
  double dissipated_last_step() const override { return c_.dissipated_last_step(); }

 private:
  ContactModel& c_;
};

TEST(ContactModel, MoveBoundSkipsSkinChecksWithoutChangingTheRebuilds) {
  Collision a, b;
  ContactModel bounded(a.model.mesh, a.model.thickness, a.params);
  ContactModel exact(b.model.mesh, b.model.thickness, b.params);
  CheckEveryStep every(exact);
  Stepper sa(a.model, a.state, 2e-8), sb(b.model, b.state, 2e-8);
  sa.add_contributor(bounded);
  sb.add_contributor(every);
  std::size_t differ = 0;
  for (int s = 0; s < 400; ++s) {
    sa.step(s % 50 == 0);  // sample steps take the full integration loop
    sb.step(s % 50 == 0);
    ASSERT_EQ(bounded.rebuilds(), exact.rebuilds()) << "step " << s;
  }
  for (std::size_t i = 0; i < a.state.x.size(); ++i)
    differ += a.state.x[i] != b.state.x[i] || a.state.y[i] != b.state.y[i];
  EXPECT_EQ(differ, 0u);
  EXPECT_GT(bounded.rebuilds(), 2u);  // the grains moved through the skin several times
  EXPECT_EQ(exact.skin_checks(), exact.evaluations());
  EXPECT_LT(bounded.skin_checks(), bounded.evaluations() / 2);
  // With the bound, the targets too far from their candidates to touch them sleep: the positions
  // above are bitwise those of visiting every target at every step.
  EXPECT_LT(bounded.target_visits(), exact.target_visits());
  std::printf(
      "%llu rebuilds in 400 steps in both; skin checks that read the nodes: %llu with the bound, %llu "
      "without; targets visited: %llu with the bound, %llu without\n",
      static_cast<unsigned long long>(bounded.rebuilds()),
      static_cast<unsigned long long>(bounded.skin_checks()),
      static_cast<unsigned long long>(exact.skin_checks()),
      static_cast<unsigned long long>(bounded.target_visits()),
      static_cast<unsigned long long>(exact.target_visits()));

  // A node moved by hand between steps by more than the skin: after forget_move_bound() the next
  // step checks the nodes and rebuilds.
  const std::uint64_t before = bounded.rebuilds();
  sa.step();
  ASSERT_EQ(bounded.rebuilds(), before);
  for (Index v = 0; v < 19; ++v) a.state.x[v] += 2.0 * bounded.skin();
  bounded.forget_move_bound();
  sa.step();
  EXPECT_EQ(bounded.rebuilds(), before + 1);
}

TEST(ContactTimeStep, PaperGrainIsLimitedByContact) {
  Model model;
  model.materials.push_back(contact_test::elastic("grain", 1150.0, 0.4e9, 0.4));
  model.mesh.add_body("small", BodyKind::grain, 0, grain_12gon(1.2e-3));
  model.mesh.add_body("large", BodyKind::grain, 0, grain_12gon(1.6e-3), {2e-3, 0.0});
  model.prepare();
  const StableStep c = contact_stable_time_step(model, ContactParams{});
  const StableStep e = element_stable_time_step(model);
  std::printf("contact dt = %.4g s (%s); element dt = %.4g s; PHYSICS.md section 0: about 1.3e-7 s\n", c.dt,
              c.limited_by.c_str(), e.dt);
  EXPECT_GT(c.dt, 1.0e-7);
  EXPECT_LT(c.dt, 1.6e-7);
  EXPECT_LT(c.dt, e.dt);
  EXPECT_NE(c.limited_by.find("small"), std::string::npos);
  // By hand for one edge: the limit scales as 1/sqrt(E_p).
  ContactParams stiff;
  stiff.penalty = 16e9;
  EXPECT_NEAR(contact_stable_time_step(model, stiff).dt, 0.5 * c.dt, 1e-12 * c.dt);
}

}  // namespace
