// Tests of the contact laws (PHYSICS.md 4.2): barycentric inside test and contacting edge, the
// normal force and penalty energy worked by hand, and friction with the return map (stick,
// slide, re-stick on reversal), and of the [contact] parameters' validation messages.
#include <gtest/gtest.h>

#include <string>

#include "../support/errors.hpp"
#include "gouge/contact/contact_law.hpp"
#include "gouge/contact/contact_params.hpp"
#include "gouge/core/error.hpp"

namespace {

using namespace gouge;

using gouge::test::error_of;

TEST(ContactLaw, BarycentricCoordinatesAreNormalisedDistances) {
  const Vec2 x0{0.0, 0.0}, x1{2.0, 0.0}, x2{0.0, 1.0};
  // At the vertices and the centroid.
  auto l = barycentric(x0, x1, x2, x0);
  EXPECT_DOUBLE_EQ(l[0], 1.0);
  EXPECT_DOUBLE_EQ(l[1], 0.0);
  EXPECT_DOUBLE_EQ(l[2], 0.0);
  l = barycentric(x0, x1, x2, (1.0 / 3.0) * (x0 + x1 + x2));
  for (double v : l) EXPECT_NEAR(v, 1.0 / 3.0, 1e-15);
  // lambda_2 = h_2 / H_2: distance to the edge x0-x1 (y = 0) over the height 1.
  l = barycentric(x0, x1, x2, {0.5, 0.25});
  EXPECT_NEAR(l[2], 0.25, 1e-15);
  // lambda_1: distance to x2-x0 (x = 0) over the height 2.
  EXPECT_NEAR(l[1], 0.25, 1e-15);
  EXPECT_NEAR(l[0] + l[1] + l[2], 1.0, 1e-15);
}

TEST(ContactLaw, InsideTestAndContactingEdge) {
  const Vec2 x0{0.0, 0.0}, x1{1.0, 0.0}, x2{0.0, 1.0};
  auto inside = [&](Vec2 p) {
    const auto l = barycentric(x0, x1, x2, p);
    return l[smallest_coordinate(l)] > 0.0;
  };
  EXPECT_TRUE(inside({0.2, 0.2}));
  EXPECT_FALSE(inside({0.6, 0.6}));   // beyond the hypotenuse
  EXPECT_FALSE(inside({-0.1, 0.5}));  // left of x = 0
  EXPECT_FALSE(inside({0.5, -1e-9}));
  EXPECT_FALSE(inside({0.5, 0.0}));  // on an edge: no penetration, no contact
  // Near the bottom edge (opposite vertex 2) the smallest coordinate is lambda_2.
  auto l = barycentric(x0, x1, x2, {0.4, 0.05});
  EXPECT_EQ(smallest_coordinate(l), 2);
  // Near the hypotenuse (opposite vertex 0).
  l = barycentric(x0, x1, x2, {0.45, 0.45});
  EXPECT_EQ(smallest_coordinate(l), 0);
}

TEST(ContactLaw, TargetPointsFollowTheMidpointRule) {
  EXPECT_DOUBLE_EQ(target_point_parameter(0, 3), 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(target_point_parameter(1, 3), 0.5);
  EXPECT_DOUBLE_EQ(target_point_parameter(2, 3), 5.0 / 6.0);
  EXPECT_DOUBLE_EQ(target_point_parameter(0, 1), 0.5);
}

TEST(ContactLaw, NormalForceAndEnergyByHand) {
  // Edge of 0.3 mm with 3 points: A = 0.1 mm. E_p = 4 GPa, t = 1 mm, penetration h = 0.2 um
  // into a contactor of height H = 0.25 mm: h/H = 8e-4.
  // f_N = 1e-4 * 4e9 * 8e-4 * 1e-3 = 0.32 N; as a spring: k_p = A E_p t / H = 1.6e6 N/m, and
  // k_p h = 1.6e6 * 2e-7 = 0.32 N; energy (1/2) k_p h^2 = 0.5 * 1.6e6 * 4e-14 = 3.2e-8 J.
  const double f = penalty_normal_force(1e-4, 4e9, 8e-4, 1e-3);
  EXPECT_NEAR(f, 0.32, 1e-15);
  const double w = penalty_energy(1e-4, 4e9, 8e-4, 2.5e-4, 1e-3);
  EXPECT_NEAR(w, 0.5 * 1.6e6 * 2e-7 * 2e-7, 1e-22);
  std::printf("f_N = %.6e N (by hand 0.32 N), energy = %.6e J (by hand 3.2e-8 J)\n", f, w);
}

TEST(ContactLaw, FrictionSticksBelowTheCapAndSlidesWithTheReturnMap) {
  const double k = 1e6, cap = 0.5, dt = 1e-6;
  // Stick: d = 1e-7 + 0.1 * 1e-6 = 2e-7, f = 0.2 N < 0.5 N.
  FrictionUpdate u = friction_update(1e-7, 0.1, dt, k, cap);
  EXPECT_FALSE(u.sliding);
  EXPECT_NEAR(u.slip, 2e-7, 1e-20);
  EXPECT_NEAR(u.force, 0.2, 1e-15);
  // Slide: trial 1 N > 0.5 N, force capped, slip reset to cap / k = 5e-7 (the return map).
  u = friction_update(9e-7, 0.1, dt, k, cap);
  EXPECT_TRUE(u.sliding);
  EXPECT_DOUBLE_EQ(u.force, 0.5);
  EXPECT_DOUBLE_EQ(u.slip, 5e-7);
  // Negative slip: the sign follows d.
  u = friction_update(-9e-7, -0.1, dt, k, cap);
  EXPECT_DOUBLE_EQ(u.force, -0.5);
  EXPECT_DOUBLE_EQ(u.slip, -5e-7);
  // Reversal after sliding re-sticks at once: from d = 5e-7 moving back by 1e-7.
  u = friction_update(5e-7, -0.1, dt, k, cap);
  EXPECT_FALSE(u.sliding);
  EXPECT_NEAR(u.force, 0.4, 1e-15);
  // No friction (mu = 0): no force, no slip kept.
  u = friction_update(3e-7, 0.1, dt, k, 0.0);
  EXPECT_EQ(u.force, 0.0);
  EXPECT_EQ(u.slip, 0.0);
}

TEST(ContactParams, DefaultsAreThoseOfThePaperAndValid) {
  ContactParams p;
  EXPECT_NO_THROW(p.validate());
  EXPECT_EQ(p.penalty, 4e9);
  EXPECT_EQ(p.points_per_edge, 3);
  EXPECT_EQ(p.friction_between(BodyKind::grain, BodyKind::plate), 0.15);
  p.set_friction(BodyKind::plate, BodyKind::grain, 0.3);
  EXPECT_EQ(p.friction_between(BodyKind::grain, BodyKind::plate), 0.3);
  EXPECT_EQ(p.friction_between(BodyKind::plate, BodyKind::grain), 0.3);
  EXPECT_EQ(p.friction_between(BodyKind::grain, BodyKind::grain), 0.15);
  EXPECT_EQ(ContactParams::friction_key(BodyKind::plate, BodyKind::grain), "grain_plate");
}

// contact.pair_penalty: E_p of one pair of kinds, symmetric; the other pairs keep contact.penalty.
TEST(ContactParams, PairPenaltyReplacesThePenaltyOfOnePairOnly) {
  ContactParams p;
  EXPECT_EQ(p.penalty_between(BodyKind::plate, BodyKind::foam), 4e9);
  p.set_pair_penalty(BodyKind::foam, BodyKind::plate, 2.5e7);
  EXPECT_NO_THROW(p.validate());
  EXPECT_EQ(p.penalty_between(BodyKind::plate, BodyKind::foam), 2.5e7);
  EXPECT_EQ(p.penalty_between(BodyKind::foam, BodyKind::plate), 2.5e7);
  EXPECT_EQ(p.penalty_between(BodyKind::grain, BodyKind::plate), 4e9);
  EXPECT_EQ(p.penalty_between(BodyKind::foam, BodyKind::foam), 4e9);
  // The largest over the pairs of a kind: the default still applies to the plate's other pairs.
  EXPECT_EQ(p.largest_penalty_of(BodyKind::plate), 4e9);
  p.set_pair_penalty(BodyKind::grain, BodyKind::grain, 8e9);
  EXPECT_EQ(p.largest_penalty_of(BodyKind::grain), 8e9);
  EXPECT_EQ(p.largest_penalty_of(BodyKind::foam), 4e9);
  p.penalty = 1e6;  // a pair without its own value follows the default
  EXPECT_EQ(p.penalty_between(BodyKind::grain, BodyKind::bar), 1e6);
  EXPECT_EQ(p.penalty_between(BodyKind::plate, BodyKind::foam), 2.5e7);
  p.set_pair_penalty(BodyKind::plate, BodyKind::foam, 0.0);
  EXPECT_EQ(p.penalty_between(BodyKind::plate, BodyKind::foam), 1e6);
}

TEST(ContactParams, ErrorsNameTheKeyTheValueAndTheRange) {
  ContactParams p;
  p.penalty = -1.0;
  std::string e = error_of([&] { p.validate(); });
  EXPECT_CONTAINS(e, "contact.penalty = -1 Pa");
  EXPECT_CONTAINS(e, "> 0");
  p = {};
  p.points_per_edge = 0;
  e = error_of([&] { p.validate(); });
  EXPECT_CONTAINS(e, "contact.points_per_edge = 0");
  EXPECT_CONTAINS(e, "[1, 16]");
  p = {};
  p.skin = -1e-5;
  e = error_of([&] { p.validate(); });
  EXPECT_CONTAINS(e, "contact.skin = -1e-05 m");
  p = {};
  p.set_friction(BodyKind::grain, BodyKind::bar, 11.0);
  e = error_of([&] { p.validate(); });
  EXPECT_CONTAINS(e, "contact.friction.grain_bar = 11");
  EXPECT_CONTAINS(e, "[0, 10]");
  p = {};
  p.friction[1][0] = 0.2;  // plate-grain only
  e = error_of([&] { p.validate(); });
  EXPECT_CONTAINS(e, "contact.friction.grain_plate");
  EXPECT_CONTAINS(e, "symmetric");
  p = {};
  p.set_pair_penalty(BodyKind::foam, BodyKind::plate, -1.0);
  e = error_of([&] { p.validate(); });
  EXPECT_CONTAINS(e, "contact.pair_penalty.plate_foam = -1 Pa");
  EXPECT_CONTAINS(e, "> 0");
  p = {};
  p.pair_penalty[2][1] = 1e7;  // foam-plate only
  e = error_of([&] { p.validate(); });
  EXPECT_CONTAINS(e, "contact.pair_penalty.plate_foam");
  EXPECT_CONTAINS(e, "symmetric");
}

}  // namespace
