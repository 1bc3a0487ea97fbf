// Tests of the 6-node composite triangle kernel (element/composite.hpp, PHYSICS.md section 3):
// conservative forces (= -dE/dx by central differences, every law), zero resultant and moment,
// uniform deformation reproduces the 3-node law exactly (stress and nodal forces of the four
// sub-triangles), the stress split of 3.3 under non-uniform deformation, zero stress under rigid
// rotation, and the viscous stress: zero for a rigid spin, dissipation rate worked out by hand.
#include "gouge/element/composite.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "../support/continuum.hpp"
#include "gouge/core/rng.hpp"
#include "gouge/element/cst.hpp"
#include "gouge/mesh/generators.hpp"

namespace {

using gouge::BodyMesh;
using gouge::Index;
using gouge::LawConstants;
using gouge::Mat2;
using gouge::PlaneMode;
using gouge::StressLaw;
using gouge::Vec2;
using gouge::test::fnorm;

constexpr StressLaw all_laws[] = {StressLaw::munjiza, StressLaw::y_compat, StressLaw::neo_hookean};
constexpr double thickness = 1.5e-3;
constexpr double youngs = 1e6, poisson = 0.45;

struct Kernel {
  gouge::Mesh mesh;
  gouge::CompositeSet set;
  std::vector<LawConstants> laws;
  std::vector<double> x, y, vx, vy, fx, fy;

  Kernel(const BodyMesh& body, const gouge::Material& material) {
    mesh.add_body("body", gouge::BodyKind::plate, 0, body);
    mesh.finalize();
    const Index law = 0;
    set = gouge::build_composite_set(mesh, std::span<const Index>(&law, 1));
    laws.push_back(gouge::law_constants(material));
    x = mesh.x0;
    y = mesh.y0;
    vx.assign(x.size(), 0.0);
    vy.assign(x.size(), 0.0);
  }
  std::size_t nodes() const { return x.size(); }
  Vec2 reference(std::size_t i) const { return {mesh.x0[i], mesh.y0[i]}; }
  Vec2 current(std::size_t i) const { return {x[i], y[i]}; }
  void place(std::size_t i, Vec2 p) {
    x[i] = p.x;
    y[i] = p.y;
  }
  gouge::NodeView view() { return {x.data(), y.data(), vx.data(), vy.data(), fx.data(), fy.data()}; }
  double forces() {
    fx.assign(x.size(), 0.0);
    fy.assign(x.size(), 0.0);
    return gouge::add_composite_forces(set, laws, thickness, view());
  }
  double energy() { return gouge::composite_strain_energy(set, laws, thickness, x.data(), y.data()); }
  std::vector<Mat2> stress() {
    std::vector<Mat2> out(mesh.tri6.size());
    gouge::composite_stress(set, laws, view(), out);
    return out;
  }
};

// One composite element with its mid-side nodes off the edge midpoints (sub-triangles still CCW).
BodyMesh one_element() {
  BodyMesh m;
  m.nodes = {{0.0, 0.0}, {1.0, 0.1}, {0.3, 0.9}, {0.52, 0.02}, {0.62, 0.55}, {0.12, 0.47}};
  m.tri6 = {{0, 1, 2, 3, 4, 5}};
  return m;
}

gouge::Material material(StressLaw law, double viscosity = 0.0) {
  return gouge::test::make_material("m", 1150.0, youngs, poisson, PlaneMode::plane_strain, law, viscosity);
}

TEST(CompositeKernel, ForcesAreMinusTheEnergyGradient) {
  const gouge::test::SingleThread serial;  // many small kernel calls, see SingleThread
  for (StressLaw law : all_laws) {
    Kernel k(gouge::perturb(gouge::rectangle_tri6(1.0, 0.8, 2, 2), 0.3, 9), material(law));
    gouge::Rng rng(4);
    const Mat2 f = Mat2::rotation(-0.6) * Mat2{1.1, -0.12, 0.07, 0.93};
    for (std::size_t i = 0; i < k.nodes(); ++i) {
      k.place(i, f * k.reference(i) + Vec2{rng.uniform(-0.02, 0.02), rng.uniform(-0.02, 0.02)});
    }
    k.forces();
    const std::vector<double> fx = k.fx, fy = k.fy;
    const double h = 1e-6;
    double worst = 0.0, scale = 0.0;
    for (std::size_t i = 0; i < k.nodes(); ++i) {
      for (int c = 0; c < 2; ++c) {
        double& q = c == 0 ? k.x[i] : k.y[i];
        const double q0 = q;
        q = q0 + h;
        const double ep = k.energy();
        q = q0 - h;
        const double em = k.energy();
        q = q0;
        const double force = c == 0 ? fx[i] : fy[i];
        worst = std::max(worst, std::abs(force + (ep - em) / (2.0 * h)));
        scale = std::max(scale, std::abs(force));
      }
    }
    std::printf("%s: max |f + dE/dx| / max|f| measured %.3e expected 0 (central differences, h = 1e-6)\n",
                gouge::stress_law_name(law), worst / scale);
    EXPECT_LT(worst / scale, 1e-7) << gouge::stress_law_name(law);
  }
}

TEST(CompositeKernel, ClosedLoopDoesNoWork) {
  const gouge::test::SingleThread serial;  // many small kernel calls, see SingleThread
  // Work of the internal forces around a closed path in configuration space (trapezoid rule on a
  // fine parametrisation), against the work scale: zero for conservative forces (PHYSICS.md 3.3).
  Kernel k(one_element(), material(StressLaw::munjiza));
  gouge::Rng rng(21);
  std::vector<Vec2> a(6), b(6);
  for (std::size_t i = 0; i < 6; ++i) {
    a[i] = {rng.uniform(-0.08, 0.08), rng.uniform(-0.08, 0.08)};
    b[i] = {rng.uniform(-0.08, 0.08), rng.uniform(-0.08, 0.08)};
  }
  auto position = [&](std::size_t i, double s) {
    return k.reference(i) + std::cos(s) * a[i] + std::sin(s) * b[i] - a[i];
  };
  const int n = 4000;
  double work = 0.0, scale = 0.0;
  std::vector<double> fx_prev, fy_prev;
  std::vector<Vec2> p_prev;
  for (int step = 0; step <= n; ++step) {
    const double s = 2.0 * std::numbers::pi * step / n;
    std::vector<Vec2> p(6);
    for (std::size_t i = 0; i < 6; ++i) {
      p[i] = position(i, s);
      k.place(i, p[i]);
    }
    k.forces();
    if (step > 0) {
      for (std::size_t i = 0; i < 6; ++i) {
        const Vec2 d = p[i] - p_prev[i];
        const double dw = 0.5 * ((k.fx[i] + fx_prev[i]) * d.x + (k.fy[i] + fy_prev[i]) * d.y);
        work += dw;
        scale += std::abs(dw);
      }
    }
    fx_prev = k.fx;
    fy_prev = k.fy;
    p_prev = p;
  }
  std::printf("closed loop: |work| / sum|dW| measured %.3e expected 0\n", std::abs(work) / scale);
  EXPECT_LT(std::abs(work) / scale, 1e-6);
}

TEST(CompositeKernel, ForcesHaveZeroResultantAndZeroMoment) {
  const gouge::test::SingleThread serial;  // many small kernel calls, see SingleThread
  gouge::Rng rng(17);
  double worst_f = 0.0, worst_m = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    Kernel k(one_element(), material(all_laws[trial % 3], trial % 2 ? 40.0 : 0.0));
    const Mat2 f = Mat2::rotation(rng.uniform(0, 2 * std::numbers::pi)) *
                   Mat2{1.0 + rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2),
                        1.0 + rng.uniform(-0.2, 0.2)};
    for (std::size_t i = 0; i < 6; ++i) {
      k.place(
          i, f * k.reference(i) + Vec2{rng.uniform(-0.03, 0.03), rng.uniform(-0.03, 0.03)} + Vec2{3.0, -2.0});
      k.vx[i] = rng.uniform(-1, 1);
      k.vy[i] = rng.uniform(-1, 1);
    }
    k.forces();
    Vec2 sum;
    double moment = 0.0, scale = 0.0;
    for (std::size_t i = 0; i < 6; ++i) {
      const Vec2 fi{k.fx[i], k.fy[i]};
      sum += fi;
      moment += gouge::cross(k.current(i) - k.current(0), fi);
      scale = std::max(scale, gouge::norm(fi));
    }
    worst_f = std::max(worst_f, gouge::norm(sum) / scale);
    worst_m = std::max(worst_m, std::abs(moment) / scale);
  }
  std::printf(
      "100 random deformations: max |sum f|/max|f| measured %.3e expected 0; max |moment|/(max|f| L) "
      "measured %.3e expected 0\n",
      worst_f, worst_m);
  EXPECT_LT(worst_f, 1e-14);
  EXPECT_LT(worst_m, 1e-14);
}

TEST(CompositeKernel, UniformDeformationGivesTheThreeNodeLaw) {
  for (StressLaw law : all_laws) {
    Kernel k(one_element(), material(law));
    const Mat2 f = Mat2::rotation(0.9) * Mat2{1.35, 0.2, -0.1, 0.8};
    for (std::size_t i = 0; i < 6; ++i) k.place(i, f * k.reference(i) + Vec2{-1.0, 0.5});
    const Mat2 s = k.stress()[0];
    const Mat2 expected = gouge::test::reference_stress(law, gouge::test::lame_mu(youngs, poisson),
                                                        gouge::test::lame_lambda_3d(youngs, poisson), f);
    std::printf(
        "%s: uniform F: |sigma - sigma_law|/|sigma_law| measured %.3e expected 0 (sigma_xx %.10e vs %.10e)\n",
        gouge::stress_law_name(law), fnorm(s - expected) / fnorm(expected), s.xx, expected.xx);
    EXPECT_LT(fnorm(s - expected) / fnorm(expected), 1e-13);

    // Nodal forces equal those of the four sub-triangles as 3-node elements with stress sigma_law.
    k.forces();
    std::vector<Vec2> expected_f(6);
    double scale = 0.0;
    for (const auto& st : gouge::composite_sub_triangles) {
      Vec2 fs[3];
      gouge::triangle_nodal_forces(k.current(st[0]), k.current(st[1]), k.current(st[2]), expected,
                                   0.5 * thickness, fs);
      for (int c = 0; c < 3; ++c) expected_f[st[c]] += fs[c];
    }
    for (const Vec2& v : expected_f) scale = std::max(scale, gouge::norm(v));
    double worst = 0.0;
    for (std::size_t i = 0; i < 6; ++i) {
      worst = std::max(worst, gouge::norm(Vec2{k.fx[i], k.fy[i]} - expected_f[i]) / scale);
    }
    std::printf(
        "%s: uniform F: max nodal force difference from the 3-node elements measured %.3e expected 0\n",
        gouge::stress_law_name(law), worst);
    EXPECT_LT(worst, 1e-13);
  }
}

TEST(CompositeKernel, StressSplitUnderNonUniformDeformation) {
  // PHYSICS.md 3.3 worked out by hand: sigma_s = (mu/J_s)(B_s - I) + g(Jbar) I per sub-triangle,
  // Jbar = sum(a_s)/sum(A_s); the reported stress is the mean weighted by the current areas a_s.
  for (StressLaw law : all_laws) {
    Kernel k(one_element(), material(law));
    gouge::Rng rng(8);
    for (std::size_t i = 0; i < 6; ++i) {
      k.place(i, k.reference(i) + Vec2{rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1)});
    }
    const double mu = gouge::test::lame_mu(youngs, poisson),
                 lambda = gouge::test::lame_lambda_3d(youngs, poisson);
    double a = 0.0, a0 = 0.0;
    std::vector<Mat2> fs;
    std::vector<double> as;
    for (const auto& st : gouge::composite_sub_triangles) {
      const Vec2 p0 = k.reference(st[0]), p1 = k.reference(st[1]), p2 = k.reference(st[2]);
      const Vec2 q0 = k.current(st[0]), q1 = k.current(st[1]), q2 = k.current(st[2]);
      const Mat2 g0 = Mat2::from_columns(p1 - p0, p2 - p0), g = Mat2::from_columns(q1 - q0, q2 - q0);
      fs.push_back(g * inverse(g0));
      as.push_back(0.5 * det(g));
      a += 0.5 * det(g);
      a0 += 0.5 * det(g0);
    }
    const double jbar = a / a0;
    const double gbar = gouge::test::reference_g(law, lambda, jbar);
    Mat2 mean{};
    for (std::size_t s = 0; s < 4; ++s) {
      const Mat2 shear = gouge::test::reference_stress(law, mu, 0.0, fs[s]);
      mean = mean + as[s] * (shear + Mat2{gbar, 0.0, 0.0, gbar});
    }
    mean = (1.0 / a) * mean;
    const Mat2 s = k.stress()[0];
    std::printf("%s: non-uniform: sigma_xx measured %.10e expected %.10e (Jbar = %.6f)\n",
                gouge::stress_law_name(law), s.xx, mean.xx, jbar);
    EXPECT_LT(fnorm(s - mean) / fnorm(mean), 1e-13);
  }
}

TEST(CompositeKernel, RigidRotationGivesZeroStress) {
  double worst = 0.0;
  for (StressLaw law : all_laws) {
    Kernel k(one_element(), material(law));
    for (double angle : {0.2, 1.0, 0.5 * std::numbers::pi, 3.0, 5.5}) {
      const Mat2 r = Mat2::rotation(angle);
      for (std::size_t i = 0; i < 6; ++i) k.place(i, r * k.reference(i) + Vec2{2.0, 7.0});
      worst = std::max(worst, fnorm(k.stress()[0]) / youngs);
      k.forces();
      for (std::size_t i = 0; i < 6; ++i)
        worst = std::max(worst, std::hypot(k.fx[i], k.fy[i]) / (youngs * thickness));
    }
  }
  std::printf("rigid rotations: max |sigma|/E measured %.3e expected 0\n", worst);
  EXPECT_LT(worst, 1e-14);
}

TEST(CompositeKernel, RigidSpinGivesNoViscousStress) {
  const double eta = 300.0, omega = -2.0;
  Kernel k(one_element(), material(StressLaw::munjiza, eta));
  const Vec2 centre{0.3, 0.2};
  gouge::Rng rng(2);
  for (std::size_t i = 0; i < 6; ++i) {
    const Vec2 p =
        Mat2{1.1, 0.0, 0.1, 0.9} * k.reference(i) + Vec2{rng.uniform(-0.03, 0.03), rng.uniform(-0.03, 0.03)};
    k.place(i, p);
    const Vec2 v = omega * gouge::perp(p - centre) + Vec2{1.0, 0.3};
    k.vx[i] = v.x;
    k.vy[i] = v.y;
  }
  const Mat2 spinning = k.stress()[0];
  const double power = k.forces();
  std::fill(k.vx.begin(), k.vx.end(), 0.0);
  std::fill(k.vy.begin(), k.vy.end(), 0.0);
  const Mat2 at_rest = k.stress()[0];
  const double visc = fnorm(spinning - at_rest) / (eta * std::abs(omega));
  std::printf(
      "rigid spin: |sigma_visc|/(eta |omega|) measured %.3e expected 0; dissipation %.3e W expected 0\n",
      visc, power);
  EXPECT_LT(visc, 1e-14);
  EXPECT_LT(std::abs(power), 1e-14 * eta * omega * omega * thickness);
}

TEST(CompositeKernel, ViscousDissipationByHand) {
  const double eta = 60.0;
  Kernel k(one_element(), material(StressLaw::munjiza, eta));
  gouge::Rng rng(12);
  for (std::size_t i = 0; i < 6; ++i) {
    k.place(i, Mat2{1.05, 0.1, -0.05, 0.97} * k.reference(i));
    k.vx[i] = rng.uniform(-1, 1);
    k.vy[i] = rng.uniform(-1, 1);
  }
  // Per sub-triangle: D_s = sym(W G^-1); viscous stress eta (D_s - tr(D_s)/2 I + tr(Dbar)/2 I) with
  // tr Dbar = sum(a_s tr D_s)/sum(a_s); dissipation sum_s a_s t sigma_visc,s : D_s.
  std::vector<Mat2> d;
  std::vector<double> as;
  double a = 0.0, tr_weighted = 0.0;
  for (const auto& st : gouge::composite_sub_triangles) {
    const Vec2 q0 = k.current(st[0]), q1 = k.current(st[1]), q2 = k.current(st[2]);
    const Vec2 u0{k.vx[st[0]], k.vy[st[0]]}, u1{k.vx[st[1]], k.vy[st[1]]}, u2{k.vx[st[2]], k.vy[st[2]]};
    const Mat2 g = Mat2::from_columns(q1 - q0, q2 - q0), w = Mat2::from_columns(u1 - u0, u2 - u0);
    const Mat2 l = w * inverse(g);
    d.push_back({l.xx, 0.5 * (l.xy + l.yx), 0.5 * (l.xy + l.yx), l.yy});
    as.push_back(0.5 * det(g));
    a += as.back();
    tr_weighted += as.back() * (l.xx + l.yy);
  }
  const double tr_bar = tr_weighted / a;
  double expected = 0.0;
  for (std::size_t s = 0; s < 4; ++s) {
    const double shift = 0.5 * (tr_bar - (d[s].xx + d[s].yy));
    const Mat2 visc = eta * Mat2{d[s].xx + shift, d[s].xy, d[s].yx, d[s].yy + shift};
    expected += as[s] * thickness * gouge::ddot(visc, d[s]);
  }
  const double power = k.forces();
  std::printf("viscous dissipation: measured %.12e W expected %.12e W\n", power, expected);
  EXPECT_NEAR(power, expected, 1e-12 * expected);

  // The power of the viscous nodal forces equals the dissipation rate.
  const std::vector<double> fx = k.fx, fy = k.fy;
  const std::vector<double> vx = k.vx, vy = k.vy;
  std::fill(k.vx.begin(), k.vx.end(), 0.0);
  std::fill(k.vy.begin(), k.vy.end(), 0.0);
  k.forces();
  double force_power = 0.0;
  for (std::size_t i = 0; i < 6; ++i) force_power -= (fx[i] - k.fx[i]) * vx[i] + (fy[i] - k.fy[i]) * vy[i];
  std::printf("power of the viscous forces: measured %.12e W expected %.12e W\n", force_power, expected);
  EXPECT_NEAR(force_power, expected, 1e-10 * expected);

  // Uniform velocity gradient: D_s = D in every sub-triangle and the rate is A t eta D:D.
  const Mat2 l{0.4, -0.9, 0.2, -0.6};
  for (std::size_t i = 0; i < 6; ++i) {
    const Vec2 v = l * k.current(i);
    k.vx[i] = v.x;
    k.vy[i] = v.y;
  }
  const Mat2 dd{l.xx, 0.5 * (l.xy + l.yx), 0.5 * (l.xy + l.yx), l.yy};
  const double uniform_expected = a * thickness * eta * gouge::ddot(dd, dd);
  const double uniform = k.forces();
  std::printf("uniform L: dissipation measured %.12e W expected %.12e W\n", uniform, uniform_expected);
  EXPECT_NEAR(uniform, uniform_expected, 1e-12 * uniform_expected);
}

// Rates on the mid-step configuration (NodeView::rate_lag = dt/2, as the Stepper sets it): the
// chord velocity of a rigid rotation by a finite step gives no viscous stress.
TEST(CompositeKernel, MidStepRateVanishesForFiniteRotationSteps) {
  const double eta = 300.0, dt = 1e-3;
  Kernel k(one_element(), material(StressLaw::munjiza, eta));
  for (double dtheta : {1e-3, 0.05, 0.3}) {
    for (std::size_t i = 0; i < 6; ++i) {
      const Vec2 arm = Mat2{1.1, 0.0, 0.1, 0.9} * k.reference(i);
      k.place(i, Mat2::rotation(2.0) * arm);
      const Vec2 v = (1.0 / dt) * ((Mat2::rotation(2.0) - Mat2::rotation(2.0 - dtheta)) * arm);
      k.vx[i] = v.x;
      k.vy[i] = v.y;
    }
    k.fx.assign(6, 0.0);
    k.fy.assign(6, 0.0);
    gouge::NodeView view = k.view();
    view.rate_lag = 0.5 * dt;
    std::vector<Mat2> moving(1), resting(1);
    gouge::composite_stress(k.set, k.laws, view, moving);
    const double power = gouge::add_composite_forces(k.set, k.laws, thickness, view);
    view.vx = nullptr;
    gouge::composite_stress(k.set, k.laws, view, resting);
    const double omega = dtheta / dt;
    const double visc = fnorm(moving[0] - resting[0]) / (eta * omega);
    std::printf("rotation step %.3g rad: |sigma_visc|/(eta omega) measured %.3e expected 0 (power %.3e W)\n",
                dtheta, visc, power);
    EXPECT_LT(visc, 1e-12);
    EXPECT_LT(std::abs(power), 1e-12 * eta * omega * omega * thickness);
  }
}

// Element colouring makes the nodal sums independent of the thread count: forces computed on one
// and on two threads agree bitwise; the viscous dissipation (a reduction) to rounding.
TEST(CompositeKernel, ForcesDoNotDependOnTheThreadCount) {
  Kernel k(gouge::perturb(gouge::rectangle_tri6(1.0, 1.0, 20, 20), 0.3, 1),
           material(StressLaw::munjiza, 30.0));
  gouge::Rng rng(5);
  for (std::size_t i = 0; i < k.nodes(); ++i) {
    k.place(i, k.reference(i) + Vec2{rng.uniform(-0.003, 0.003), rng.uniform(-0.003, 0.003)});
    k.vx[i] = rng.uniform(-1, 1);
    k.vy[i] = rng.uniform(-1, 1);
  }
  double power[2];
  std::vector<double> fx[2], fy[2];
  for (int threads = 1; threads <= 2; ++threads) {
    omp_set_num_threads(threads);
    power[threads - 1] = k.forces();
    fx[threads - 1] = k.fx;
    fy[threads - 1] = k.fy;
  }
  const gouge::test::SingleThread restore;
  std::printf("1 vs 2 threads: forces identical %s; dissipation %.17e vs %.17e W\n",
              fx[0] == fx[1] && fy[0] == fy[1] ? "yes" : "no", power[0], power[1]);
  EXPECT_TRUE(fx[0] == fx[1]);
  EXPECT_TRUE(fy[0] == fy[1]);
  EXPECT_NEAR(power[0], power[1], 1e-12 * power[0]);
}

}  // namespace
