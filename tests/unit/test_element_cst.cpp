// Tests of the 3-node finite-strain triangle kernel (element/cst.hpp, PHYSICS.md 2.1-2.5):
// balance of the nodal forces (zero resultant and zero moment), forces = -dE/dx by central
// differences of the strain energy for every law, objectivity (zero stress under rigid rotation,
// sigma -> R sigma R^T for a rotated pre-stretched element), and the viscous stress eta D: zero for
// a rigid spin, and a dissipation rate equal to a t eta D:D worked out by hand.
#include "gouge/element/cst.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "../support/continuum.hpp"
#include "gouge/core/rng.hpp"
#include "gouge/material/constitutive.hpp"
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
constexpr double thickness = 2e-3;

// A mesh, its kernel data and node arrays the kernels read and write.
struct Kernel {
  gouge::Mesh mesh;
  gouge::CstSet set;
  std::vector<LawConstants> laws;
  std::vector<double> x, y, vx, vy, fx, fy;

  Kernel(const BodyMesh& body, const gouge::Material& material) {
    mesh.add_body("body", gouge::BodyKind::block, 0, body);
    mesh.finalize();
    const Index law = 0;
    set = gouge::build_cst_set(mesh, std::span<const Index>(&law, 1));
    laws.push_back(gouge::law_constants(material));
    x = mesh.x0;
    y = mesh.y0;
    vx.assign(x.size(), 0.0);
    vy.assign(x.size(), 0.0);
  }
  std::size_t nodes() const { return x.size(); }
  Vec2 reference(std::size_t i) const { return {mesh.x0[i], mesh.y0[i]}; }
  void place(std::size_t i, Vec2 p) {
    x[i] = p.x;
    y[i] = p.y;
  }
  Vec2 current_minus(std::size_t i, double lag) const { return Vec2{x[i], y[i]} - lag * Vec2{vx[i], vy[i]}; }
  gouge::NodeView view() { return {x.data(), y.data(), vx.data(), vy.data(), fx.data(), fy.data()}; }
  // Internal forces (returned in fx, fy) and the viscous dissipation rate.
  double forces() {
    fx.assign(x.size(), 0.0);
    fy.assign(x.size(), 0.0);
    return gouge::add_cst_forces(set, laws, thickness, view());
  }
  double energy() { return gouge::cst_strain_energy(set, laws, thickness, x.data(), y.data()); }
  std::vector<Mat2> stress() {
    std::vector<Mat2> out(mesh.tri3.size());
    gouge::cst_stress(set, laws, view(), out);
    return out;
  }
};

BodyMesh one_triangle(Vec2 a, Vec2 b, Vec2 c) {
  BodyMesh m;
  m.nodes = {a, b, c};
  m.tri3 = {{0, 1, 2}};
  return m;
}

gouge::Material material(StressLaw law, double viscosity = 0.0) {
  return gouge::test::make_material("m", 2000.0, 1e6, 0.3, PlaneMode::plane_strain, law, viscosity);
}

Mat2 random_f(gouge::Rng& rng, double amount) {
  return {1.0 + rng.uniform(-amount, amount), rng.uniform(-amount, amount), rng.uniform(-amount, amount),
          1.0 + rng.uniform(-amount, amount)};
}

TEST(CstKernel, ForcesHaveZeroResultantAndZeroMoment) {
  const gouge::test::SingleThread serial;  // many small kernel calls, see SingleThread
  gouge::Rng rng(11);
  double worst_f = 0.0, worst_m = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const StressLaw law = all_laws[trial % 3];
    Kernel k(one_triangle({0.0, 0.0}, {1.0 + rng.uniform(0, 1), rng.uniform(-0.3, 0.3)},
                          {rng.uniform(-0.5, 0.5), 0.5 + rng.uniform(0, 1)}),
             material(law, trial % 2 ? 50.0 : 0.0));
    const Mat2 f = Mat2::rotation(rng.uniform(0, 2 * std::numbers::pi)) * random_f(rng, 0.3);
    const Vec2 shift{rng.uniform(-5, 5), rng.uniform(-5, 5)};
    for (std::size_t i = 0; i < 3; ++i) {
      k.place(i, f * k.reference(i) + shift);
      k.vx[i] = rng.uniform(-1, 1);
      k.vy[i] = rng.uniform(-1, 1);
    }
    k.forces();
    Vec2 sum;
    double moment = 0.0, scale = 0.0;
    for (std::size_t i = 0; i < 3; ++i) {
      const Vec2 fi{k.fx[i], k.fy[i]};
      sum += fi;
      // Moment about the first node, so that the translation does not inflate round-off.
      moment += gouge::cross(Vec2{k.x[i] - k.x[0], k.y[i] - k.y[0]}, fi);
      scale = std::max(scale, gouge::norm(fi));
    }
    worst_f = std::max(worst_f, gouge::norm(sum) / scale);
    worst_m = std::max(worst_m, std::abs(moment) / scale);
  }
  std::printf(
      "200 random deformations: max |sum f|/max|f| measured %.3e expected 0; max |sum x x f|/(max|f| L) "
      "measured %.3e expected 0\n",
      worst_f, worst_m);
  EXPECT_LT(worst_f, 1e-14);
  EXPECT_LT(worst_m, 1e-14);
}

TEST(CstKernel, ForcesAreMinusTheEnergyGradient) {
  const gouge::test::SingleThread serial;  // many small kernel calls, see SingleThread
  for (StressLaw law : all_laws) {
    Kernel k(gouge::perturb(gouge::rectangle_tri3(1.0, 0.8, 3, 2), 0.3, 5), material(law));
    gouge::Rng rng(3);
    const Mat2 f = Mat2::rotation(0.4) * Mat2{1.15, 0.1, -0.05, 0.9};
    for (std::size_t i = 0; i < k.nodes(); ++i) {
      k.place(i, f * k.reference(i) + Vec2{rng.uniform(-0.04, 0.04), rng.uniform(-0.04, 0.04)});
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
        const double grad = (ep - em) / (2.0 * h);
        const double force = c == 0 ? fx[i] : fy[i];
        worst = std::max(worst, std::abs(force + grad));
        scale = std::max(scale, std::abs(force));
      }
    }
    std::printf("%s: max |f + dE/dx| / max|f| measured %.3e expected 0 (central differences, h = 1e-6)\n",
                gouge::stress_law_name(law), worst / scale);
    EXPECT_LT(worst / scale, 1e-7) << gouge::stress_law_name(law);
  }
}

TEST(CstKernel, StressIsTheLawOfTheDeformationGradient) {
  for (StressLaw law : all_laws) {
    Kernel k(one_triangle({0.1, 0.2}, {1.3, 0.1}, {0.4, 1.1}), material(law));
    const Mat2 f{1.4, 0.2, -0.1, 0.75};
    for (std::size_t i = 0; i < 3; ++i) k.place(i, f * k.reference(i) + Vec2{2.0, -1.0});
    const Mat2 s = k.stress()[0];
    const double e = 1e6, nu = 0.3;
    const Mat2 expected = gouge::test::reference_stress(law, gouge::test::lame_mu(e, nu),
                                                        gouge::test::lame_lambda_3d(e, nu), f);
    std::printf("%s: sigma = [%.10e %.10e; %.10e %.10e] expected [%.10e %.10e; %.10e %.10e]\n",
                gouge::stress_law_name(law), s.xx, s.xy, s.yx, s.yy, expected.xx, expected.xy, expected.yx,
                expected.yy);
    EXPECT_LT(fnorm(s - expected) / fnorm(expected), 1e-13);
    // Nodal forces (t/2) sigma n_jk: node 0 gets half the traction on the opposite edge 1-2.
    k.forces();
    const Vec2 x1{k.x[1], k.y[1]}, x2{k.x[2], k.y[2]};
    const Vec2 n12{x2.y - x1.y, x1.x - x2.x};
    const Vec2 f0 = 0.5 * thickness * (expected * n12);
    EXPECT_NEAR(k.fx[0], f0.x, 1e-12 * gouge::norm(f0));
    EXPECT_NEAR(k.fy[0], f0.y, 1e-12 * gouge::norm(f0));
  }
}

TEST(CstKernel, RigidRotationGivesZeroStress) {
  double worst = 0.0;
  for (StressLaw law : all_laws) {
    Kernel k(one_triangle({0.0, 0.0}, {1.0, 0.2}, {0.3, 0.8}), material(law));
    for (double angle : {0.1, 1.0, 0.5 * std::numbers::pi, 2.5, std::numbers::pi, 4.0, 6.0}) {
      const Mat2 r = Mat2::rotation(angle);
      for (std::size_t i = 0; i < 3; ++i) k.place(i, r * k.reference(i) + Vec2{0.7, -3.0});
      worst = std::max(worst, fnorm(k.stress()[0]) / 1e6);
      k.forces();
      for (std::size_t i = 0; i < 3; ++i)
        worst = std::max(worst, std::hypot(k.fx[i], k.fy[i]) / (1e6 * thickness));
    }
  }
  std::printf("rigid rotations: max |sigma|/E measured %.3e expected 0\n", worst);
  EXPECT_LT(worst, 1e-14);
}

TEST(CstKernel, StressOfARotatedElementRotatesWithIt) {
  for (StressLaw law : all_laws) {
    Kernel k(one_triangle({0.0, 0.0}, {1.0, 0.1}, {0.2, 0.9}), material(law));
    const Mat2 stretch{1.3, 0.15, 0.05, 0.85};
    for (std::size_t i = 0; i < 3; ++i) k.place(i, stretch * k.reference(i));
    const Mat2 s0 = k.stress()[0];
    double worst = 0.0;
    for (double angle : {0.3, 0.5 * std::numbers::pi, 2.0, std::numbers::pi, 5.0}) {
      const Mat2 r = Mat2::rotation(angle);
      for (std::size_t i = 0; i < 3; ++i) k.place(i, r * (stretch * k.reference(i)) + Vec2{4.0, 1.0});
      const Mat2 expected = r * s0 * transpose(r);
      worst = std::max(worst, fnorm(k.stress()[0] - expected) / fnorm(s0));
    }
    std::printf("%s: max |sigma(RF) - R sigma(F) R^T| / |sigma| measured %.3e expected 0\n",
                gouge::stress_law_name(law), worst);
    EXPECT_LT(worst, 1e-14);
  }
}

TEST(CstKernel, RigidSpinGivesNoViscousStress) {
  const double eta = 200.0;
  Kernel k(one_triangle({0.0, 0.0}, {1.0, 0.1}, {0.2, 0.9}), material(StressLaw::munjiza, eta));
  const Mat2 stretch{1.2, 0.1, 0.0, 0.9};
  const Vec2 centre{0.4, 0.3};
  const double omega = 3.0;
  for (std::size_t i = 0; i < 3; ++i) {
    const Vec2 p = stretch * k.reference(i);
    k.place(i, p);
    const Vec2 v = omega * gouge::perp(p - centre) + Vec2{0.5, -0.2};
    k.vx[i] = v.x;
    k.vy[i] = v.y;
  }
  const Mat2 with_spin = k.stress()[0];
  const double power = k.forces();
  std::fill(k.vx.begin(), k.vx.end(), 0.0);
  std::fill(k.vy.begin(), k.vy.end(), 0.0);
  const Mat2 at_rest = k.stress()[0];
  const double visc = fnorm(with_spin - at_rest) / (eta * omega);
  std::printf(
      "rigid spin: |sigma_visc|/(eta omega) measured %.3e expected 0; dissipation %.3e W expected 0\n", visc,
      power);
  EXPECT_LT(visc, 1e-14);
  EXPECT_LT(std::abs(power), 1e-14 * eta * omega * omega * thickness);
}

TEST(CstKernel, ViscousStressAndDissipationFollowEtaD) {
  const double eta = 75.0;
  Kernel k(one_triangle({0.0, 0.0}, {1.0, 0.1}, {0.2, 0.9}), material(StressLaw::munjiza, eta));
  const Mat2 f{1.1, 0.3, -0.1, 0.95};
  const Mat2 l{0.7, -1.3, 0.4, -0.2};  // velocity gradient of a linear velocity field
  for (std::size_t i = 0; i < 3; ++i) {
    const Vec2 p = f * k.reference(i) + Vec2{1.0, 2.0};
    k.place(i, p);
    const Vec2 v = l * (p - Vec2{1.0, 2.0}) + Vec2{-0.3, 0.8};
    k.vx[i] = v.x;
    k.vy[i] = v.y;
  }
  // By hand: D = sym(L); current area from the shoelace formula; rate a t eta D:D.
  const double dxx = l.xx, dyy = l.yy, dxy = 0.5 * (l.xy + l.yx);
  const double area = 0.5 * ((k.x[1] - k.x[0]) * (k.y[2] - k.y[0]) - (k.x[2] - k.x[0]) * (k.y[1] - k.y[0]));
  const double expected_power = area * thickness * eta * (dxx * dxx + dyy * dyy + 2.0 * dxy * dxy);
  const double power = k.forces();
  std::printf("viscous dissipation: measured %.12e W expected %.12e W\n", power, expected_power);
  EXPECT_NEAR(power, expected_power, 1e-13 * expected_power);

  const Mat2 total = k.stress()[0];
  const Mat2 elastic = gouge::test::reference_stress(StressLaw::munjiza, gouge::test::lame_mu(1e6, 0.3),
                                                     gouge::test::lame_lambda_3d(1e6, 0.3), f);
  const Mat2 visc_expected{eta * dxx, eta * dxy, eta * dxy, eta * dyy};
  std::printf("viscous stress xy: measured %.12e expected %.12e\n", (total - elastic).xy, visc_expected.xy);
  EXPECT_LT(fnorm(total - elastic - visc_expected), 1e-9 * fnorm(visc_expected));

  // The power of the viscous nodal forces, -sum f_visc . v, equals the dissipation rate.
  std::vector<double> fx = k.fx, fy = k.fy;
  std::fill(k.vx.begin(), k.vx.end(), 0.0);
  std::fill(k.vy.begin(), k.vy.end(), 0.0);
  k.forces();
  double force_power = 0.0;
  for (std::size_t i = 0; i < 3; ++i) {
    const Vec2 p{k.x[i], k.y[i]};
    const Vec2 v = l * (p - Vec2{1.0, 2.0}) + Vec2{-0.3, 0.8};
    force_power -= (fx[i] - k.fx[i]) * v.x + (fy[i] - k.fy[i]) * v.y;
  }
  std::printf("power of the viscous forces: measured %.12e W expected %.12e W\n", force_power,
              expected_power);
  EXPECT_NEAR(force_power, expected_power, 1e-10 * expected_power);
}

// The Stepper hands the kernel v^{n-1/2} with x^n and rate_lag = dt/2 (NodeView): the rate is
// taken on x^n - (dt/2) v^{n-1/2} = x^{n-1/2}. For the chord velocity of a rigid rotation by a
// finite angle per step this makes L skew, so D = 0; on x^n itself D would be (1 - cos dtheta)/dt I.
TEST(CstKernel, MidStepRateVanishesForFiniteRotationSteps) {
  const double eta = 200.0, dt = 1e-3;
  Kernel k(one_triangle({0.0, 0.0}, {1.0, 0.1}, {0.2, 0.9}), material(StressLaw::munjiza, eta));
  const Mat2 stretch{1.2, 0.1, 0.0, 0.9};
  for (double dtheta : {1e-3, 0.05, 0.3}) {
    const double angle = 0.8;
    for (std::size_t i = 0; i < 3; ++i) {
      const Vec2 arm = stretch * k.reference(i);
      k.place(i, Mat2::rotation(angle) * arm);
      const Vec2 v = (1.0 / dt) * ((Mat2::rotation(angle) - Mat2::rotation(angle - dtheta)) * arm);
      k.vx[i] = v.x;
      k.vy[i] = v.y;
    }
    const double omega = dtheta / dt;
    gouge::NodeView view = k.view();
    std::vector<Mat2> moving(1), resting(1);
    view.rate_lag = 0.5 * dt;
    gouge::cst_stress(k.set, k.laws, view, moving);
    view.vx = nullptr;
    gouge::cst_stress(k.set, k.laws, view, resting);
    const double visc = fnorm(moving[0] - resting[0]) / (eta * omega);
    k.fx.assign(3, 0.0);
    k.fy.assign(3, 0.0);
    view = k.view();
    view.rate_lag = 0.5 * dt;
    const double power = gouge::add_cst_forces(k.set, k.laws, thickness, view);
    // Without the lag: the spurious isotropic rate (1 - cos dtheta)/dt.
    std::vector<Mat2> at_end(1);
    gouge::cst_stress(k.set, k.laws, k.view(), at_end);
    const double spurious = fnorm(at_end[0] - resting[0]) / eta;
    const double expected_spurious = std::sqrt(2.0) * (1.0 - std::cos(dtheta)) / dt;
    std::printf(
        "rotation step %.3g rad: |sigma_visc|/(eta omega) measured %.3e expected 0 (power %.3e W); on x^n "
        "|D| measured %.6e expected %.6e 1/s\n",
        dtheta, visc, power, spurious, expected_spurious);
    EXPECT_LT(visc, 1e-12);
    EXPECT_LT(std::abs(power), 1e-12 * eta * omega * omega * thickness);
    EXPECT_NEAR(spurious, expected_spurious, 1e-6 * expected_spurious);
  }
}

// With a lag, D = sym(W (G - lag W)^-1) for a linear velocity field, worked out by hand.
TEST(CstKernel, RateUsesTheLaggedConfiguration) {
  const double eta = 75.0, lag = 0.02;
  Kernel k(one_triangle({0.0, 0.0}, {1.0, 0.1}, {0.2, 0.9}), material(StressLaw::munjiza, eta));
  const Mat2 l{0.7, -1.3, 0.4, -0.2};
  for (std::size_t i = 0; i < 3; ++i) {
    const Vec2 p = Mat2{1.1, 0.3, -0.1, 0.95} * k.reference(i);
    k.place(i, p);
    const Vec2 v = l * p;
    k.vx[i] = v.x;
    k.vy[i] = v.y;
  }
  // x - lag v = (I - lag L) x, so the lagged gradient is L (I - lag L)^-1.
  const Mat2 lagged = l * inverse(Mat2::identity() - lag * l);
  const Mat2 d = gouge::sym(lagged);
  const Vec2 m0 = k.current_minus(0, lag), m1 = k.current_minus(1, lag), m2 = k.current_minus(2, lag);
  const double area = 0.5 * gouge::cross(m1 - m0, m2 - m0);
  k.fx.assign(3, 0.0);
  k.fy.assign(3, 0.0);
  gouge::NodeView view = k.view();
  view.rate_lag = lag;
  const double power = gouge::add_cst_forces(k.set, k.laws, thickness, view);
  const double expected = area * thickness * eta * gouge::ddot(d, d);
  std::printf("lagged rate: dissipation measured %.12e W expected %.12e W\n", power, expected);
  EXPECT_NEAR(power, expected, 1e-12 * expected);
  std::vector<Mat2> with(1), without(1);
  gouge::cst_stress(k.set, k.laws, view, with);
  view.vx = nullptr;
  gouge::cst_stress(k.set, k.laws, view, without);
  EXPECT_LT(fnorm(with[0] - without[0] - eta * d), 1e-9 * eta * fnorm(d));
}

TEST(CstKernel, EveryElementAndForceSlotIsUsedOnce) {
  Kernel k(gouge::rectangle_tri3(2.0, 1.0, 6, 3), material(StressLaw::munjiza));
  const std::size_t n = k.mesh.tri3.size();
  std::vector<int> seen(n, 0);
  for (const gouge::ElementBatch& b : k.set.batches) {
    for (unsigned i = b.begin; i < b.end; ++i) ++seen[k.set.element[i]];
  }
  for (int s : seen) EXPECT_EQ(s, 1);
  // Slot k of element i (k * n + i) goes to node k of that element, once.
  const gouge::NodeGather& g = k.set.gather;
  std::vector<int> slot_used(3 * n, 0);
  for (std::size_t q = 0; q < g.node.size(); ++q) {
    for (Index j = g.begin[q]; j < g.begin[q + 1]; ++j) {
      const std::size_t slot = g.slot[j], i = slot % n, corner = slot / n;
      const Index node = corner == 0 ? k.set.n0[i] : corner == 1 ? k.set.n1[i] : k.set.n2[i];
      EXPECT_EQ(node, g.node[q]);
      ++slot_used[slot];
    }
  }
  for (int u : slot_used) EXPECT_EQ(u, 1);
}

// Grains (bodies of one repeated mesh) are computed four at a time with their nodes' sums in
// registers (CstSet::GrainMesh): the forces are bitwise those of the general way (slots and node
// gather), which the same set takes with the grain blocks removed. 11 grains of two sizes and two
// materials (blocks of 4, 4 and 3 lanes) beside a rectangle body. With viscosity in one grain law
// every element goes the general way, viscous stress and dissipation included.
TEST(CstKernel, GrainBlocksGiveTheForcesOfTheGeneralWay) {
  for (const double eta : {0.0, 30.0})
    for (StressLaw law : all_laws) {
      gouge::Mesh mesh;
      std::vector<Index> body_law;
      mesh.add_body("block", gouge::BodyKind::block, 0, gouge::rectangle_tri3(0.01, 0.005, 4, 2),
                    Vec2{0.0, -0.01});
      body_law.push_back(0);
      for (int g = 0; g < 11; ++g) {
        const double d = g % 3 == 0 ? 1.2e-3 : 1.6e-3;
        mesh.add_body("grain_" + std::to_string(g), gouge::BodyKind::grain, 0, gouge::grain_12gon(d),
                      Vec2{2e-3 * g, 0.0});
        body_law.push_back(g < 8 ? 1 : 2);  // two grain materials (laws 1 and 2)
      }
      mesh.finalize();
      gouge::CstSet set = gouge::build_cst_set(mesh, body_law);
      const std::vector<LawConstants> laws = {
          gouge::law_constants(material(law)),
          gouge::law_constants(
              gouge::test::make_material("g1", 1150.0, 0.4e9, 0.4, PlaneMode::plane_stress, law, 0.0)),
          gouge::law_constants(
              gouge::test::make_material("g2", 1150.0, 0.2e9, 0.3, PlaneMode::plane_stress, law, eta))};
      ASSERT_EQ(set.grain_blocks.size(), 3u);  // 8 grains of law 1, 3 of law 2
      std::size_t lanes = 0;
      for (const auto& b : set.grain_blocks) lanes += b.lanes;
      EXPECT_EQ(lanes, 11u);
      EXPECT_EQ(set.grain.nodes(), mesh.bodies[1].node_count());
      EXPECT_EQ(set.grain.element.size(), 24u);
      // Without the blocks: every element the general way.
      gouge::CstSet general = set;
      general.grain_blocks.clear();
      gouge::Rng rng(11);
      std::vector<double> x = mesh.x0, y = mesh.y0, vx(x.size(), 0.0), vy(x.size(), 0.0);
      for (std::size_t i = 0; i < x.size(); ++i) {
        x[i] += rng.uniform(-5e-5, 5e-5);
        y[i] += rng.uniform(-5e-5, 5e-5);
        vx[i] = rng.uniform(-0.1, 0.1);
        vy[i] = rng.uniform(-0.1, 0.1);
      }
      std::vector<double> fx[2], fy[2];
      double power[2];
      for (int way = 0; way < 2; ++way) {
        fx[way].assign(x.size(), 0.25);  // added to what is there
        fy[way].assign(x.size(), -0.5);
        const gouge::NodeView view{x.data(), y.data(), vx.data(), vy.data(), fx[way].data(), fy[way].data()};
        power[way] = gouge::add_cst_forces(way == 0 ? set : general, laws, thickness, view);
      }
      EXPECT_TRUE(fx[0] == fx[1]) << gouge::stress_law_name(law) << ", eta " << eta;
      EXPECT_TRUE(fy[0] == fy[1]) << gouge::stress_law_name(law) << ", eta " << eta;
      EXPECT_EQ(power[0], power[1]);
      EXPECT_EQ(power[0] > 0.0, eta > 0.0);
      double largest = 0.0;
      for (std::size_t i = 0; i < x.size(); ++i) largest = std::max(largest, std::abs(fx[1][i] - 0.25));
      EXPECT_GT(largest, 1e-3);  // the perturbation loads every grain
    }
}

// Element colouring makes the nodal sums independent of the thread count: forces computed on one
// and on two threads agree bitwise; the viscous dissipation (a reduction) to rounding.
TEST(CstKernel, ForcesDoNotDependOnTheThreadCount) {
  Kernel k(gouge::perturb(gouge::rectangle_tri3(1.0, 1.0, 40, 40), 0.3, 1),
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
