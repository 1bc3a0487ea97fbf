// Patch tests on irregular meshes (PHYSICS.md 7.1 (a)): the boundary nodes of a perturbed
// rectangle are placed on the linear field x = F X + c and held; the interior nodes start at their
// reference positions and are relaxed to static equilibrium by dynamic relaxation. Every element
// must then carry the imposed deformation gradient and the stress of the law at F (to 1e-10
// relative), and the reaction on each side must equal the traction of that stress,
// sum over the side's nodes of (t/2) sigma n_e over their boundary edges (current, length-scaled
// outward normals). 3-node and 6-node composite meshes; a small strain with the default law and a
// finite strain (stretch and 30 degree rotation) with the neo-Hookean law.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "../support/continuum.hpp"
#include "gouge/core/rng.hpp"
#include "gouge/element/composite.hpp"
#include "gouge/element/cst.hpp"
#include "gouge/mesh/generators.hpp"
#include "gouge/solver/time_step.hpp"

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
constexpr double width = 1.0, height = 0.8;

struct PatchCase {
  const char* name;
  bool composite;
  StressLaw law;
  Mat2 f;
};

void run_patch(const PatchCase& pc) {
  const gouge::test::SingleThread serial;
  const BodyMesh body = pc.composite ? gouge::perturb(gouge::rectangle_tri6(width, height, 4, 3), 0.3, 7)
                                     : gouge::perturb(gouge::rectangle_tri3(width, height, 7, 6), 0.3, 7);
  Model model = gouge::test::one_body_model(
      body, gouge::test::make_material("m", density, youngs, poisson, PlaneMode::plane_strain, pc.law),
      thickness);
  const char* sides[] = {"left", "right", "bottom", "top"};
  for (const char* side : sides)
    model.constraints.push_back(gouge::test::fix(side, body.node_sets.at(side), true, true));
  model.prepare();

  // Boundary nodes on the linear field; interior nodes off it by up to 0.15 h in a random direction.
  const Vec2 shift{0.013, -0.021};
  const double h = width / (pc.composite ? 8.0 : 7.0);
  const auto mask = gouge::test::constrained_mask(model);
  gouge::Rng rng(99);
  State s = State::at_rest(model);
  for (Index v = 0; v < model.mesh.node_count(); ++v) {
    Vec2 p = pc.f * model.mesh.reference(v) + shift;
    if (!mask[v]) p += 0.15 * h * Vec2{rng.uniform(-1, 1), rng.uniform(-1, 1)};
    s.x[v] = p.x;
    s.y[v] = p.y;
  }
  Stepper st(model, s, 0.5 * gouge::element_stable_time_step(model).dt);
  const double mu = gouge::test::lame_mu(youngs, poisson),
               lambda = gouge::test::lame_lambda_3d(youngs, poisson);
  const Mat2 sigma = gouge::test::reference_stress(pc.law, mu, lambda, pc.f);
  gouge::test::RelaxOptions opt;
  opt.max_steps = 20000;
  // Position round-off (1e-16 m) times the stiffness E t gives a floor of about 1e-12 N here; an
  // out-of-balance force f leaves a strain error of about f/(E t h).
  opt.force_tolerance = 1e-11 * fnorm(sigma) * h * thickness;
  const auto relaxed = gouge::test::relax(model, s, st, opt);
  std::printf("%s: relaxed in %llu steps, residual force %.3e N (tolerance %.3e N)\n", pc.name,
              static_cast<unsigned long long>(relaxed.steps), relaxed.residual, opt.force_tolerance);
  ASSERT_TRUE(relaxed.converged);

  // Deformation gradient of every linear triangle from the node positions (computed here).
  double worst_f = 0.0;
  for (const gouge::Tri3& t : model.mesh.triangles) {
    const Vec2 p0 = model.mesh.reference(t[0]), p1 = model.mesh.reference(t[1]),
               p2 = model.mesh.reference(t[2]);
    const Vec2 q0{s.x[t[0]], s.y[t[0]]}, q1{s.x[t[1]], s.y[t[1]]}, q2{s.x[t[2]], s.y[t[2]]};
    const Mat2 fe = Mat2::from_columns(q1 - q0, q2 - q0) * inverse(Mat2::from_columns(p1 - p0, p2 - p0));
    worst_f = std::max(worst_f, fnorm(fe - pc.f) / fnorm(pc.f - Mat2::identity()));
  }
  // Element stresses reported by the kernels.
  const gouge::NodeView view{s.x.data(), s.y.data(), s.vx.data(), s.vy.data(), nullptr, nullptr};
  std::vector<Mat2> stresses(pc.composite ? model.mesh.tri6.size() : model.mesh.tri3.size());
  if (pc.composite) {
    gouge::composite_stress(model.composite, model.laws, view, stresses);
  } else {
    gouge::cst_stress(model.cst, model.laws, view, stresses);
  }
  double worst_s = 0.0;
  for (const Mat2& se : stresses) worst_s = std::max(worst_s, fnorm(se - sigma) / fnorm(sigma));
  std::printf(
      "%s: max |F_e - F|/|F - I| measured %.3e expected 0; max |sigma_e - sigma|/|sigma| measured %.3e "
      "expected 0 (sigma_xx = %.10e Pa)\n",
      pc.name, worst_f, worst_s, sigma.xx);
  EXPECT_LT(worst_f, 1e-10);
  EXPECT_LT(worst_s, 1e-10);

  // Reactions: (t/2) sigma n_e to both ends of every boundary edge, summed over each side's nodes.
  std::vector<Vec2> traction(model.mesh.node_count());
  for (const gouge::BoundaryEdge& e : model.mesh.boundary_edges) {
    const Vec2 n{s.y[e.b] - s.y[e.a], s.x[e.a] - s.x[e.b]};
    const Vec2 half = 0.5 * thickness * (sigma * n);
    traction[e.a] += half;
    traction[e.b] += half;
  }
  for (const char* side : sides) {
    Vec2 expected;
    for (Index v : model.mesh.node_set(std::string("body.") + side)) expected += traction[v];
    const Vec2 r = st.reaction(side);
    std::printf("%s: reaction on %-6s measured (%+.10e, %+.10e) N expected (%+.10e, %+.10e) N\n", pc.name,
                side, r.x, r.y, expected.x, expected.y);
    const double scale = fnorm(sigma) * width * thickness;
    EXPECT_LT(gouge::norm(r - expected), 1e-10 * scale) << side;
  }
}

TEST(PatchTest, ThreeNodeSmallStrain) {
  run_patch({"3-node, small strain", false, StressLaw::munjiza, Mat2{1.01, 0.004, -0.003, 0.992}});
}

TEST(PatchTest, ThreeNodeFiniteStrain) {
  run_patch({"3-node, finite strain", false, StressLaw::neo_hookean,
             Mat2::rotation(std::numbers::pi / 6.0) * Mat2{1.3, 0.1, 0.0, 0.85}});
}

TEST(PatchTest, CompositeSmallStrain) {
  run_patch({"composite, small strain", true, StressLaw::munjiza, Mat2{1.01, 0.004, -0.003, 0.992}});
}

TEST(PatchTest, CompositeFiniteStrain) {
  run_patch({"composite, finite strain", true, StressLaw::neo_hookean,
             Mat2::rotation(std::numbers::pi / 6.0) * Mat2{1.3, 0.1, 0.0, 0.85}});
}

}  // namespace
