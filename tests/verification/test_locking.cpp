// Volumetric locking (PHYSICS.md 3.6).
// (a) Thick-walled cylinder, plane strain, a = 1 m, b = 2 m, internal pressure p (an EdgeLoad on
//     the inner edges), quarter model with symmetry rollers, static solution by dynamic relaxation
//     (Underwood's adaptive mass damping, tests/support/continuum.hpp) until the inner radial
//     displacement has settled to 1e-5. Lame:
//     u_r(a) = (1 + nu) p a^2 / (E (b^2 - a^2)) [(1 - 2 nu) a + b^2/a].
//     The composite mesh (20 x 20 elements, radial x hoop) must be within 2 % at nu = 0.49 and
//     0.4999 and no worse at 0.4999; the 3-node mesh on the same nodes (40 x 40 cells) locks.
// (c) The same cylinder in plane stress, u_r = p a^2 / (E (b^2 - a^2)) [(1 - nu) a + (1 + nu) b^2/a]:
//     no locking, both element types close.
// (b) Cook's membrane, plane strain, E = 250, nu = 0.4999, total shear F = 100 on the right edge:
//     the composite converges monotonically to about 7.7 under refinement (2 to 32 elements per
//     side, linear static solutions); the 3-node element stalls far below.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "../support/continuum.hpp"
#include "../support/linear_static.hpp"
#include "gouge/element/composite.hpp"
#include "gouge/element/cst.hpp"
#include "gouge/mesh/generators.hpp"
#include "gouge/solver/time_step.hpp"

namespace {

using gouge::BodyMesh;
using gouge::Index;
using gouge::Model;
using gouge::PlaneMode;
using gouge::State;
using gouge::Stepper;
using gouge::Vec2;

constexpr double youngs = 1e6, density = 1000.0, thickness = 1.0;
constexpr double r_in = 1.0, r_out = 2.0;
// p/E = 1e-4: strains ~2e-4, so the finite-strain response (follower pressure, geometry) differs
// from the linear solution by ~2e-4 relative.
constexpr double pressure = 1e-4 * youngs;

// Time step safety factor on element_stable_time_step for these static runs. Measured on the
// nu = 0.4999 cylinder: the 3-node mesh goes unstable at 1.1, the composite between 1.3 and 1.6.
constexpr double dt_safety = 0.9;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct Static {
  double value = 0.0;
  double mean_stress_spread = 0.0;  // cylinder: max |(s_xx + s_yy)/2 - p a^2/(b^2 - a^2)| / p over elements
  std::uint64_t steps = 0;
  double seconds = 0.0;
  bool converged = false;
};

// A structured 3-node mesh of the image of the unit square under `map` with every cell cut along
// the same diagonal (lower left to upper right): the classic pattern on which the 3-node element
// locks. (The generators alternate the diagonals; see the report of each test.) Node sets and
// edge sets named like the generators' for the four sides, and "tip" at the (1, 1) corner.
template <typename Map>
BodyMesh uniform_diagonal_mesh(int nx, int ny, Map map, const char* left, const char* right,
                               const char* bottom, const char* top) {
  BodyMesh m;
  auto id = [&](int i, int j) { return static_cast<Index>(j * (nx + 1) + i); };
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i)
      m.nodes.push_back(map(static_cast<double>(i) / nx, static_cast<double>(j) / ny));
  }
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      m.tri3.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.tri3.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  for (int j = 0; j <= ny; ++j) {
    m.node_sets[left].push_back(id(0, j));
    m.node_sets[right].push_back(id(nx, j));
  }
  for (int i = 0; i <= nx; ++i) {
    m.node_sets[bottom].push_back(id(i, 0));
    m.node_sets[top].push_back(id(i, ny));
  }
  for (int j = 0; j < ny; ++j) {
    m.edge_sets[left].push_back({id(0, j + 1), id(0, j)});
    m.edge_sets[right].push_back({id(nx, j), id(nx, j + 1)});
  }
  m.node_sets["tip"] = {id(nx, ny)};
  return m;
}

BodyMesh uniform_diagonal_annulus(int n_radial, int n_hoop) {
  auto map = [](double xi, double eta) {
    const double r = r_in + (r_out - r_in) * xi;
    if (eta == 1.0) return Vec2{0.0, r};
    const double theta = 0.5 * std::numbers::pi * eta;
    return Vec2{r * std::cos(theta), r * std::sin(theta)};
  };
  return uniform_diagonal_mesh(n_radial, n_hoop, map, "inner", "outer", "x_axis", "y_axis");
}

BodyMesh uniform_diagonal_cook(int n) {
  auto map = [](double xi, double eta) {
    const Vec2 p0{0.0, 0.0}, p1{48.0, 44.0}, p2{48.0, 60.0}, p3{0.0, 44.0};
    return (1.0 - xi) * (1.0 - eta) * p0 + xi * (1.0 - eta) * p1 + xi * eta * p2 + (1.0 - xi) * eta * p3;
  };
  return uniform_diagonal_mesh(n, n, map, "left", "right", "bottom", "top");
}

enum class Mesh { composite, tri3, tri3_uniform };

// Mean radial displacement of the inner surface.
Static cylinder(Mesh kind, PlaneMode mode, double nu, int n) {
  const gouge::test::SingleThread serial;
  const bool composite = kind == Mesh::composite;
  const auto t0 = std::chrono::steady_clock::now();
  const BodyMesh body = composite            ? gouge::quarter_annulus_tri6(r_in, r_out, n, n)
                        : kind == Mesh::tri3 ? gouge::quarter_annulus_tri3(r_in, r_out, 2 * n, 2 * n)
                                             : uniform_diagonal_annulus(2 * n, 2 * n);
  Model model = gouge::test::one_body_model(body, gouge::test::make_material("m", density, youngs, nu, mode),
                                            thickness);
  model.constraints.push_back(gouge::test::fix("y_axis", body.node_sets.at("y_axis"), true, false));
  model.constraints.push_back(gouge::test::fix("x_axis", body.node_sets.at("x_axis"), false, true));
  model.mesh.finalize();
  gouge::EdgeLoad load;
  load.name = "pressure";
  load.edges = model.mesh.edge_set("body.inner");
  load.pressure = pressure;
  model.edge_loads.push_back(load);
  model.prepare();
  State s = State::at_rest(model);
  Stepper st(model, s, dt_safety * gouge::element_stable_time_step(model).dt);
  const auto& inner = model.mesh.node_set("body.inner");
  auto radial = [&] {
    double u_r = 0.0;
    for (Index v : inner) {
      const Vec2 x0 = model.mesh.reference(v);
      const Vec2 u{s.x[v] - x0.x, s.y[v] - x0.y};
      u_r += gouge::dot(u, (1.0 / gouge::norm(x0)) * x0) / static_cast<double>(inner.size());
    }
    return u_r;
  };
  const double h = (r_out - r_in) / (2 * n);
  gouge::test::RelaxOptions opt;
  opt.max_steps = 200000;
  opt.check_every = 200;
  opt.force_tolerance = 1e-3 * pressure * h * thickness;
  opt.monitor = radial;
  opt.monitor_tolerance = 1e-5;
  const auto r = gouge::test::relax(model, s, st, opt);
  Static out;
  out.steps = r.steps;
  out.converged = r.converged;
  out.value = radial();
  // Lame: sigma_rr + sigma_thetatheta = 2 p a^2/(b^2 - a^2) everywhere, so the in-plane mean stress
  // of every element should be p a^2/(b^2 - a^2); its spread shows pressure checkerboarding.
  const gouge::NodeView view{s.x.data(), s.y.data(), nullptr, nullptr, nullptr, nullptr};
  std::vector<gouge::Mat2> stress(composite ? model.mesh.tri6.size() : model.mesh.tri3.size());
  if (composite) {
    gouge::composite_stress(model.composite, model.laws, view, stress);
  } else {
    gouge::cst_stress(model.cst, model.laws, view, stress);
  }
  const double mean_exact = pressure * r_in * r_in / (r_out * r_out - r_in * r_in);
  for (const gouge::Mat2& m : stress) {
    out.mean_stress_spread =
        std::max(out.mean_stress_spread, std::abs(0.5 * (m.xx + m.yy) - mean_exact) / pressure);
  }
  out.seconds = seconds_since(t0);
  return out;
}

double lame_plane_strain(double nu) {
  return (1.0 + nu) * pressure * r_in * r_in / (youngs * (r_out * r_out - r_in * r_in)) *
         ((1.0 - 2.0 * nu) * r_in + r_out * r_out / r_in);
}

double lame_plane_stress(double nu) {
  return pressure * r_in * r_in / (youngs * (r_out * r_out - r_in * r_in)) *
         ((1.0 - nu) * r_in + (1.0 + nu) * r_out * r_out / r_in);
}

// Cook's membrane (E = 250, nu = 0.4999, plane strain, thickness 1, left edge clamped, total
// shear F = 100 spread uniformly over the right edge): the vertical deflection of the top-right
// corner. Linear static solution (tests/support/linear_static.hpp), or dynamic relaxation with the
// Stepper and an EdgeLoad at 1e-4 of the load (linear range), scaled back.
Model cook_model(Mesh kind, int n) {
  const BodyMesh body = kind == Mesh::composite ? gouge::cook_membrane_tri6(n)
                        : kind == Mesh::tri3    ? gouge::cook_membrane_tri3(n)
                                                : uniform_diagonal_cook(n);
  Model model = gouge::test::one_body_model(
      body, gouge::test::make_material("m", 1.0, 250.0, 0.4999, PlaneMode::plane_strain), 1.0);
  model.constraints.push_back(gouge::test::fix("clamp", body.node_sets.at("left"), true, true));
  model.mesh.finalize();
  gouge::EdgeLoad shear;
  shear.name = "shear";
  shear.edges = model.mesh.edge_set("body.right");
  shear.traction = {0.0, 100.0 / 16.0};  // Pa over the 16-long right edge
  model.edge_loads.push_back(shear);
  model.prepare();
  return model;
}

Static cook_linear(Mesh kind, int n) {
  const gouge::test::SingleThread serial;
  const auto t0 = std::chrono::steady_clock::now();
  const Model model = cook_model(kind, n);
  // Consistent nodal forces of the uniform traction: half of each edge's resultant to each end.
  std::vector<double> fx(model.mesh.node_count(), 0.0), fy(model.mesh.node_count(), 0.0);
  for (Index e : model.edge_loads[0].edges) {
    const gouge::BoundaryEdge& be = model.mesh.boundary_edges[e];
    const double len = gouge::norm(model.mesh.reference(be.b) - model.mesh.reference(be.a));
    fy[be.a] += 0.5 * model.edge_loads[0].traction.y * len * model.thickness;
    fy[be.b] += 0.5 * model.edge_loads[0].traction.y * len * model.thickness;
  }
  const auto u = gouge::test::solve_linear_static(model, fx, fy, gouge::test::constrained_mask(model));
  Static out;
  out.value = u.uy[model.mesh.node_set("body.tip").front()];
  out.converged = std::isfinite(out.value);
  out.seconds = seconds_since(t0);
  return out;
}

Static cook_relaxed(Mesh kind, int n) {
  const gouge::test::SingleThread serial;
  const auto t0 = std::chrono::steady_clock::now();
  const Model model = cook_model(kind, n);
  const double scale = 1e-4;
  State s = State::at_rest(model);
  Stepper st(model, s, dt_safety * gouge::element_stable_time_step(model).dt);
  st.set_load_factor("shear", scale);
  const Index tip = model.mesh.node_set("body.tip").front();
  auto deflection = [&] { return (s.y[tip] - model.mesh.y0[tip]) / scale; };
  gouge::test::RelaxOptions opt;
  opt.max_steps = 200000;
  opt.check_every = 200;
  opt.force_tolerance = 1e-3 * scale * 100.0 / n;
  opt.monitor = deflection;
  opt.monitor_tolerance = 1e-5;
  const auto r = gouge::test::relax(model, s, st, opt);
  Static out;
  out.steps = r.steps;
  out.converged = r.converged;
  out.value = deflection();
  out.seconds = seconds_since(t0);
  return out;
}

Static cylinder_linear(Mesh kind, PlaneMode mode, double nu, int n) {
  const gouge::test::SingleThread serial;
  const auto t0 = std::chrono::steady_clock::now();
  const BodyMesh body = kind == Mesh::composite ? gouge::quarter_annulus_tri6(r_in, r_out, n, n)
                        : kind == Mesh::tri3    ? gouge::quarter_annulus_tri3(r_in, r_out, 2 * n, 2 * n)
                                                : uniform_diagonal_annulus(2 * n, 2 * n);
  Model model = gouge::test::one_body_model(body, gouge::test::make_material("m", density, youngs, nu, mode),
                                            thickness);
  model.constraints.push_back(gouge::test::fix("y_axis", body.node_sets.at("y_axis"), true, false));
  model.constraints.push_back(gouge::test::fix("x_axis", body.node_sets.at("x_axis"), false, true));
  model.prepare();
  std::vector<double> fx(model.mesh.node_count(), 0.0), fy(model.mesh.node_count(), 0.0);
  for (Index e : model.mesh.edge_set("body.inner")) {
    const gouge::BoundaryEdge& be = model.mesh.boundary_edges[e];
    // Pressure pushes inward: -(p t / 2) n at both ends, n the length-scaled outward normal.
    const Vec2 nrm{model.mesh.y0[be.b] - model.mesh.y0[be.a], model.mesh.x0[be.a] - model.mesh.x0[be.b]};
    for (Index v : {be.a, be.b}) {
      fx[v] -= 0.5 * pressure * thickness * nrm.x;
      fy[v] -= 0.5 * pressure * thickness * nrm.y;
    }
  }
  const auto u = gouge::test::solve_linear_static(model, fx, fy, gouge::test::constrained_mask(model));
  Static out;
  const auto& inner = model.mesh.node_set("body.inner");
  for (Index v : inner) {
    const Vec2 x0 = model.mesh.reference(v);
    out.value +=
        gouge::dot(Vec2{u.ux[v], u.uy[v]}, (1.0 / gouge::norm(x0)) * x0) / static_cast<double>(inner.size());
  }
  out.converged = std::isfinite(out.value);
  out.seconds = seconds_since(t0);
  return out;
}

TEST(Locking, ThickCylinderPlaneStrainComposite) {
  const double nus[2] = {0.49, 0.4999};
  double error[2];
  for (int k = 0; k < 2; ++k) {
    const double exact = lame_plane_strain(nus[k]);
    const Static c = cylinder(Mesh::composite, PlaneMode::plane_strain, nus[k], 20);
    error[k] = std::abs(c.value - exact) / exact;
    std::printf(
        "cylinder, plane strain, nu = %g, composite 20 x 20: u_r(a) measured %.6e m expected %.6e m (error "
        "%.3f %%; %llu steps, %.1f s); max |mean stress - p/3|/p measured %.4f expected < 0.1\n",
        nus[k], c.value, exact, 100.0 * error[k], static_cast<unsigned long long>(c.steps), c.seconds,
        c.mean_stress_spread);
    EXPECT_TRUE(c.converged);
    EXPECT_LT(c.mean_stress_spread, 0.1);
    EXPECT_LT(error[k], 0.02);
  }
  // No worse at 0.4999 than at 0.49. The errors agree to a few thousandths of a per cent (the
  // linear static solution on this mesh gives 0.0584 % and 0.0587 %); locking would add several per
  // cent (ThickCylinderPlaneStrainThreeNode), so the comparison allows 0.1 % of u_r for that noise.
  std::printf(
      "composite error at nu = 0.4999 minus error at nu = 0.49: measured %+.4f %% expected <= 0 (+0.1 %% "
      "allowed)\n",
      100.0 * (error[1] - error[0]));
  EXPECT_LT(error[1] - error[0], 1e-3);
}

// The 3-node element on the same nodes (40 x 40 cells). Cut along one diagonal, it locks: the error
// grows from 0.5 % at nu = 0.49 to 7.5 % at 0.4999 (measured). On the generators' alternating
// diagonals it does not lock in this axisymmetric problem (0.06 % at 0.4999, measured with the
// linear static solve): the 3-node locking demonstration needs the uniform-diagonal mesh.
TEST(Locking, ThickCylinderPlaneStrainThreeNode) {
  double error[2];
  const double nus[2] = {0.49, 0.4999};
  for (int k = 0; k < 2; ++k) {
    const double exact = lame_plane_strain(nus[k]);
    const Static t = cylinder(Mesh::tri3_uniform, PlaneMode::plane_strain, nus[k], 20);
    error[k] = std::abs(t.value - exact) / exact;
    std::printf(
        "cylinder, plane strain, nu = %g, 3-node 40 x 40 uniform diagonals: u_r(a) measured %.6e m expected "
        "%.6e m (error %.3f %%; %llu steps, %.1f s); max |mean stress - p/3|/p %.3f\n",
        nus[k], t.value, exact, 100.0 * error[k], static_cast<unsigned long long>(t.steps), t.seconds,
        t.mean_stress_spread);
    EXPECT_TRUE(t.converged);
  }
  EXPECT_GT(error[1], 0.05);
  EXPECT_GT(error[1], 5.0 * error[0]);
  const double exact = lame_plane_strain(0.4999);
  const Static alt = cylinder_linear(Mesh::tri3, PlaneMode::plane_strain, 0.4999, 20);
  const double alt_error = std::abs(alt.value - exact) / exact;
  std::printf(
      "cylinder, plane strain, nu = 0.4999, 3-node 40 x 40 alternating diagonals (linear static solve): "
      "u_r(a) "
      "measured %.6e m expected %.6e m (error %.3f %%)\n",
      alt.value, exact, 100.0 * alt_error);
  EXPECT_LT(alt_error, 0.02);
}

// Plane stress: lambda* = E nu/(1 - nu^2) stays comparable to mu, so neither element locks. Both
// must be within 1 % (measured: 0.03 % each).
TEST(Locking, ThickCylinderPlaneStressControl) {
  const double nu = 0.49;
  const double exact = lame_plane_stress(nu);
  const Static c = cylinder(Mesh::composite, PlaneMode::plane_stress, nu, 20);
  const Static t = cylinder(Mesh::tri3_uniform, PlaneMode::plane_stress, nu, 20);
  const double ec = std::abs(c.value - exact) / exact, et = std::abs(t.value - exact) / exact;
  std::printf(
      "cylinder, plane stress, nu = %g: u_r(a) expected %.6e m; composite 20 x 20 measured %.6e m (error "
      "%.3f %%, %.1f s); 3-node 40 x 40 uniform diagonals measured %.6e m (error %.3f %%, %.1f s)\n",
      nu, exact, c.value, 100.0 * ec, c.seconds, t.value, 100.0 * et, t.seconds);
  EXPECT_TRUE(c.converged);
  EXPECT_TRUE(t.converged);
  EXPECT_LT(ec, 0.01);
  EXPECT_LT(et, 0.01);
}

// Cook's membrane under refinement, by the linear static solve (dynamic relaxation would need
// ~1e5 steps per refinement at nu = 0.4999; CookStaticSolveAgreesWithDynamicRelaxation checks the
// two agree). Reference: about 7.75-7.77 (PHYSICS.md 3.6 (b)).
TEST(Locking, CookMembraneConvergence) {
  const int ns[5] = {2, 4, 8, 16, 32};
  double comp[5], alt[5], uni[5];
  for (int k = 0; k < 5; ++k) {
    comp[k] = cook_linear(Mesh::composite, ns[k]).value;
    alt[k] = cook_linear(Mesh::tri3, ns[k]).value;
    uni[k] = cook_linear(Mesh::tri3_uniform, ns[k]).value;
    std::printf(
        "Cook's membrane, %2d per side: tip deflection composite %.4f, 3-node alternating diagonals %.4f, "
        "3-node uniform diagonals %.4f (reference ~7.75)\n",
        ns[k], comp[k], alt[k], uni[k]);
  }
  for (int k = 1; k < 5; ++k) EXPECT_GT(comp[k], comp[k - 1]) << ns[k];
  std::printf(
      "composite: finest %.4f expected 7.75 within 2 %% (error %.2f %%); 16 per side within %.2f %% of the "
      "finest\n",
      comp[4], 100.0 * std::abs(comp[4] - 7.75) / 7.75, 100.0 * std::abs(comp[3] - comp[4]) / comp[4]);
  EXPECT_NEAR(comp[4], 7.75, 0.02 * 7.75);
  EXPECT_NEAR(comp[3], comp[4], 0.02 * comp[4]);
  // The uniformly cut 3-node mesh stalls far below: under a third of the answer at 32 per side.
  EXPECT_LT(uni[4], 0.35 * comp[4]);
  EXPECT_LT(uni[4] - uni[3], 0.05 * comp[4]);
}

TEST(Locking, CookStaticSolveAgreesWithDynamicRelaxation) {
  const Static lin = cook_linear(Mesh::composite, 4);
  const Static dr = cook_relaxed(Mesh::composite, 4);
  std::printf(
      "Cook's membrane, composite 4 per side: dynamic relaxation %.6f (%llu steps, %.1f s), linear static "
      "%.6f (relative difference %.2e)\n",
      dr.value, static_cast<unsigned long long>(dr.steps), dr.seconds, lin.value,
      std::abs(dr.value - lin.value) / lin.value);
  EXPECT_TRUE(dr.converged);
  EXPECT_NEAR(dr.value, lin.value, 5e-4 * lin.value);
}

}  // namespace
