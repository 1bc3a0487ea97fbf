// Uniaxial stress and strain (PHYSICS.md 7.2). A perturbed strip is stretched to lambda_1 along x
// (left side on rollers, one corner pinned, right side held at x = lambda_1 L) with the lateral
// faces free, and relaxed to static equilibrium. The deformation is homogeneous, F = diag(lambda_1,
// lambda_2), and the semi-analytic solution of the law follows from sigma_22(lambda_1, lambda_2) = 0,
// solved here for lambda_2 by Newton's method: sigma_11 must agree to 1e-8 relative at
// lambda_1 = 1.5 for every law, plane mode and element type. At small strain the slope
// sigma_11/eps_11 must be E (plane stress) or E/(1 - nu^2) (plane strain) within 0.1 %, and with the
// lateral faces held as well (eps_22 = 0) lambda + 2 mu: the default law gives the physical
// lambda, while y_compat gives 2 lambda + 2 mu, the Y2D reading of the input (PHYSICS.md 2.2).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "../support/continuum.hpp"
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

constexpr double youngs = 1e6, poisson = 0.3, density = 1000.0, thickness = 0.01;
constexpr double length = 2.0, height = 1.0;
constexpr StressLaw all_laws[] = {StressLaw::munjiza, StressLaw::y_compat, StressLaw::neo_hookean};

struct Uniaxial {
  double sigma11 = 0.0;   // mean over the elements (Pa)
  double spread = 0.0;    // max |sigma_e - mean| / |mean| over the elements and components
  double sigma22 = 0.0;   // mean (Pa)
  double lambda2 = 0.0;   // from the top-right node
  double reaction = 0.0;  // x reaction on the right side (N)
  double current_height = 0.0;
};

Uniaxial stretch(bool composite, StressLaw law, PlaneMode mode, double lambda1, bool lateral_held) {
  const gouge::test::SingleThread serial;
  const BodyMesh body = composite ? gouge::perturb(gouge::rectangle_tri6(length, height, 3, 2), 0.3, 3)
                                  : gouge::perturb(gouge::rectangle_tri3(length, height, 6, 3), 0.3, 3);
  Model model = gouge::test::one_body_model(
      body, gouge::test::make_material("m", density, youngs, poisson, mode, law), thickness);
  model.constraints.push_back(gouge::test::fix("left", body.node_sets.at("left"), true, false));
  model.constraints.push_back(gouge::test::fix("right", body.node_sets.at("right"), true, false));
  if (lateral_held) {
    model.constraints.push_back(gouge::test::fix("bottom", body.node_sets.at("bottom"), false, true));
    model.constraints.push_back(gouge::test::fix("top", body.node_sets.at("top"), false, true));
  } else {
    model.constraints.push_back(gouge::test::fix("pin", {body.node_sets.at("left").front()}, false, true));
  }
  model.prepare();
  State s = State::at_rest(model);
  for (Index v = 0; v < model.mesh.node_count(); ++v) s.x[v] = lambda1 * model.mesh.x0[v];
  Stepper st(model, s, 0.5 * gouge::element_stable_time_step(model).dt);
  gouge::test::RelaxOptions opt;
  opt.max_steps = 40000;
  // An out-of-balance force f leaves a relative stress error of about f / (|sigma| h t) (h ~ 0.3 m).
  const double scale = youngs * std::max(std::abs(lambda1 - 1.0), 1e-6);
  opt.force_tolerance = std::max(1e-12 * scale * 0.3 * thickness, 1e-14 * youngs * 0.3 * thickness);
  const auto r = gouge::test::relax(model, s, st, opt);
  EXPECT_TRUE(r.converged) << "residual " << r.residual << " after " << r.steps << " steps";

  const gouge::NodeView view{s.x.data(), s.y.data(), nullptr, nullptr, nullptr, nullptr};
  std::vector<Mat2> stress(composite ? model.mesh.tri6.size() : model.mesh.tri3.size());
  if (composite) {
    gouge::composite_stress(model.composite, model.laws, view, stress);
  } else {
    gouge::cst_stress(model.cst, model.laws, view, stress);
  }
  Uniaxial u;
  for (const Mat2& m : stress) {
    u.sigma11 += m.xx / static_cast<double>(stress.size());
    u.sigma22 += m.yy / static_cast<double>(stress.size());
  }
  for (const Mat2& m : stress) {
    u.spread = std::max({u.spread, std::abs(m.xx - u.sigma11), std::abs(m.yy - u.sigma22), std::abs(m.xy)});
  }
  u.spread /= std::abs(u.sigma11);
  const Index corner = body.node_sets.at("top").back();
  u.lambda2 = s.y[corner] / model.mesh.y0[corner];
  u.current_height = s.y[corner] - s.y[body.node_sets.at("bottom").back()];
  u.reaction = st.reaction("right").x;
  return u;
}

// The law written out: sigma_11 and sigma_22 of F = diag(l1, l2), and d sigma_22 / d l2.
struct Law {
  StressLaw law;
  double mu, lambda;
  double g(double j) const { return gouge::test::reference_g(law, lambda, j); }
  double dg(double j) const {
    switch (law) {
      case StressLaw::munjiza:
        return 0.5 * lambda * (1.0 + 1.0 / (j * j));
      case StressLaw::y_compat:
        return lambda * (1.0 + 1.0 / (j * j));
      case StressLaw::neo_hookean:
        return lambda * (1.0 - std::log(j)) / (j * j);
    }
    return 0.0;
  }
  double s11(double l1, double l2) const { return mu / (l1 * l2) * (l1 * l1 - 1.0) + g(l1 * l2); }
  double s22(double l1, double l2) const { return mu / (l1 * l2) * (l2 * l2 - 1.0) + g(l1 * l2); }
  double ds22(double l1, double l2) const {
    // d/dl2 of mu (l2^2 - 1)/(l1 l2) + g(l1 l2)
    return mu / l1 * (1.0 + 1.0 / (l2 * l2)) + l1 * dg(l1 * l2);
  }
  // lambda_2 with sigma_22 = 0 by Newton's method from lambda_2 = 1.
  double free_lambda2(double l1) const {
    double l2 = 1.0;
    for (int k = 0; k < 50; ++k) {
      const double step = s22(l1, l2) / ds22(l1, l2);
      l2 -= step;
      if (std::abs(step) < 1e-15) break;
    }
    return l2;
  }
};

Law law_of(StressLaw law, PlaneMode mode) {
  return {law, gouge::test::lame_mu(youngs, poisson), gouge::test::lame_lambda_2d(youngs, poisson, mode)};
}

void large_stretch(bool composite) {
  const char* kind = composite ? "composite" : "3-node";
  const double lambda1 = 1.5;
  for (PlaneMode mode : {PlaneMode::plane_stress, PlaneMode::plane_strain}) {
    for (StressLaw law : all_laws) {
      const Law ref = law_of(law, mode);
      const double l2 = ref.free_lambda2(lambda1);
      const double s11 = ref.s11(lambda1, l2);
      const Uniaxial u = stretch(composite, law, mode, lambda1, false);
      std::printf(
          "%s %s %s, lambda_1 = 1.5: sigma_11 measured %.12e expected %.12e Pa (rel. error %.2e); lambda_2 "
          "measured %.12f expected %.12f; element spread %.1e\n",
          kind, gouge::plane_mode_name(mode), gouge::stress_law_name(law), u.sigma11, s11,
          std::abs(u.sigma11 - s11) / s11, u.lambda2, l2, u.spread);
      EXPECT_NEAR(u.sigma11, s11, 1e-8 * s11);
      EXPECT_NEAR(u.lambda2, l2, 1e-8);
      EXPECT_LT(std::abs(u.sigma22), 1e-8 * s11);
      EXPECT_LT(u.spread, 1e-8);
      // The right side carries sigma_11 times the current height and thickness.
      const double force = s11 * l2 * height * thickness;
      EXPECT_NEAR(u.reaction, force, 1e-8 * force);
    }
  }
}

TEST(Uniaxial, ThreeNodeLargeStretchMatchesTheLaw) {
  large_stretch(false);
}
TEST(Uniaxial, CompositeLargeStretchMatchesTheLaw) {
  large_stretch(true);
}

void small_strain_slopes(bool composite) {
  const char* kind = composite ? "composite" : "3-node";
  const double eps = 1e-5;
  const double mu = gouge::test::lame_mu(youngs, poisson),
               lambda = gouge::test::lame_lambda_3d(youngs, poisson);
  struct Case {
    PlaneMode mode;
    StressLaw law;
    bool held;
    double expected;
    const char* what;
  };
  const Case cases[] = {
      {PlaneMode::plane_stress, StressLaw::munjiza, false, youngs, "E"},
      {PlaneMode::plane_stress, StressLaw::neo_hookean, false, youngs, "E"},
      {PlaneMode::plane_strain, StressLaw::munjiza, false, youngs / (1.0 - poisson * poisson),
       "E/(1 - nu^2)"},
      {PlaneMode::plane_strain, StressLaw::neo_hookean, false, youngs / (1.0 - poisson * poisson),
       "E/(1 - nu^2)"},
      {PlaneMode::plane_strain, StressLaw::munjiza, true, lambda + 2.0 * mu, "lambda + 2 mu"},
      {PlaneMode::plane_strain, StressLaw::neo_hookean, true, lambda + 2.0 * mu, "lambda + 2 mu"},
      {PlaneMode::plane_stress, StressLaw::munjiza, true, youngs / (1.0 - poisson * poisson),
       "lambda* + 2 mu = E/(1 - nu^2)"},
      {PlaneMode::plane_strain, StressLaw::y_compat, true, 2.0 * lambda + 2.0 * mu,
       "2 lambda + 2 mu (Y2D reading)"},
  };
  for (const Case& c : cases) {
    const Uniaxial u = stretch(composite, c.law, c.mode, 1.0 + eps, c.held);
    const double slope = u.sigma11 / eps;
    std::printf("%s %s %s, %s: slope sigma_11/eps_11 measured %.6e expected %s = %.6e Pa (rel. error %.2e)\n",
                kind, gouge::plane_mode_name(c.mode), gouge::stress_law_name(c.law),
                c.held ? "lateral strain held" : "lateral faces free", slope, c.what, c.expected,
                std::abs(slope - c.expected) / c.expected);
    EXPECT_NEAR(slope, c.expected, 1e-3 * c.expected);
  }
}

TEST(Uniaxial, ThreeNodeSmallStrainSlopes) {
  small_strain_slopes(false);
}
TEST(Uniaxial, CompositeSmallStrainSlopes) {
  small_strain_slopes(true);
}

}  // namespace
