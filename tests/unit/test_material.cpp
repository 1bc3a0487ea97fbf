// Tests of gouge::Material and the stress laws (material/material.hpp, material/constitutive.hpp):
// Lame constants and the plane-stress reduction (PHYSICS.md 2.3), the small-strain lambda of each
// law (2.2), wave speeds (1.4), validation messages naming the key, and the law functions
// themselves (stress-free reference state, U' = g, sigma = (1/J) dW/dF F^T).
#include "gouge/material/material.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "../support/continuum.hpp"
#include "gouge/material/constitutive.hpp"

namespace {

using gouge::LawConstants;
using gouge::Mat2;
using gouge::Material;
using gouge::PlaneMode;
using gouge::StressLaw;
using gouge::test::error_of;
using gouge::test::make_material;

double& component(Mat2& a, int k) {
  switch (k) {
    case 0:
      return a.xx;
    case 1:
      return a.xy;
    case 2:
      return a.yx;
    default:
      return a.yy;
  }
}

constexpr StressLaw all_laws[] = {StressLaw::munjiza, StressLaw::y_compat, StressLaw::neo_hookean};

TEST(Material, LameConstantsInPlaneStrain) {
  const Material m = make_material("rock", 2600.0, 30e9, 0.25, PlaneMode::plane_strain);
  const LawConstants c = gouge::law_constants(m);
  const double mu = 30e9 / (2.0 * 1.25), lambda = 30e9 * 0.25 / (1.25 * 0.5);
  std::printf("plane strain: mu measured %.10e expected %.10e; lambda measured %.10e expected %.10e\n", c.mu,
              mu, c.lambda, lambda);
  EXPECT_NEAR(c.mu, mu, 1e-14 * mu);
  EXPECT_NEAR(c.lambda, lambda, 1e-14 * lambda);
  EXPECT_EQ(c.eta, 0.0);
  EXPECT_EQ(c.law, StressLaw::munjiza);
}

TEST(Material, PlaneStressReducesLambda) {
  for (double nu : {0.0, 0.2, 0.4, 0.49, 0.4999, -0.3}) {
    const double e = 2.5e6;
    Material m = make_material("plate", 1150.0, e, nu, PlaneMode::plane_stress, StressLaw::munjiza, 3.0);
    const LawConstants c = gouge::law_constants(m);
    const double mu = e / (2.0 * (1.0 + nu));
    const double lambda3d = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
    const double reduced = e * nu / (1.0 - nu * nu);
    // The two forms of PHYSICS.md 2.3 agree: lambda* = 2 lambda mu / (lambda + 2 mu) = E nu / (1 - nu^2).
    const double reduced_from_3d = 2.0 * lambda3d * mu / (lambda3d + 2.0 * mu);
    std::printf("nu = %g: lambda* measured %.10e expected %.10e (2 lambda mu/(lambda + 2 mu) = %.10e)\n", nu,
                c.lambda, reduced, reduced_from_3d);
    EXPECT_NEAR(c.mu, mu, 1e-14 * mu);
    EXPECT_NEAR(c.lambda, reduced, 1e-13 * std::abs(reduced) + 1e-9);
    EXPECT_NEAR(reduced_from_3d, reduced, 1e-9 * e);
    EXPECT_EQ(c.eta, 3.0);
  }
}

TEST(Material, EffectiveLambdaOfEachLaw) {
  for (StressLaw law : all_laws) {
    const Material m = make_material("m", 1000.0, 1e9, 0.3, PlaneMode::plane_strain, law);
    const LawConstants c = gouge::law_constants(m);
    const double lambda = 1e9 * 0.3 / (1.3 * 0.4);
    // y_compat uses g = lambda (J - 1/J), whose small-strain Lame constant is 2 lambda (PHYSICS.md 2.2).
    const double expected = law == StressLaw::y_compat ? 2.0 * lambda : lambda;
    std::printf("%s: effective lambda measured %.10e expected %.10e\n", gouge::stress_law_name(law),
                gouge::effective_lambda(c), expected);
    EXPECT_NEAR(gouge::effective_lambda(c), expected, 1e-13 * expected);
    EXPECT_EQ(c.law, law);
  }
}

TEST(Material, WaveSpeeds) {
  const double rho = 1150.0, e = 2.5e6, nu = 0.49;
  const double mu = e / (2.0 * (1.0 + nu));
  const Material ps = make_material("plate", rho, e, nu, PlaneMode::plane_stress);
  const double cp_stress = std::sqrt(e / (rho * (1.0 - nu * nu)));
  std::printf("plane stress c_p measured %.10e expected %.10e\n", gouge::dilatational_wave_speed(ps),
              cp_stress);
  EXPECT_NEAR(gouge::dilatational_wave_speed(ps), cp_stress, 1e-13 * cp_stress);

  const Material pe = make_material("plate", rho, e, nu, PlaneMode::plane_strain);
  const double lambda = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
  const double cp_strain = std::sqrt((lambda + 2.0 * mu) / rho);
  // Equivalent 3D form: sqrt(E (1 - nu) / (rho (1 + nu)(1 - 2 nu))).
  const double cp_strain_3d = std::sqrt(e * (1.0 - nu) / (rho * (1.0 + nu) * (1.0 - 2.0 * nu)));
  std::printf("plane strain c_p measured %.10e expected %.10e (%.10e)\n", gouge::dilatational_wave_speed(pe),
              cp_strain, cp_strain_3d);
  EXPECT_NEAR(gouge::dilatational_wave_speed(pe), cp_strain, 1e-13 * cp_strain);
  EXPECT_NEAR(cp_strain, cp_strain_3d, 1e-12 * cp_strain);

  const double cs = std::sqrt(mu / rho);
  for (const Material* m : {&ps, &pe}) {
    std::printf("c_s measured %.10e expected %.10e\n", gouge::shear_wave_speed(*m), cs);
    EXPECT_NEAR(gouge::shear_wave_speed(*m), cs, 1e-13 * cs);
  }

  // The paper's grains: c = sqrt(E / (rho (1 - nu^2))) = 643 m/s (PHYSICS.md section 0).
  const Material grain = make_material("grain", 1150.0, 0.4e9, 0.4, PlaneMode::plane_stress);
  std::printf("G18 grain c_p measured %.4f expected ~643\n", gouge::dilatational_wave_speed(grain));
  EXPECT_NEAR(gouge::dilatational_wave_speed(grain), 643.0, 0.5);

  // y_compat doubles the volumetric stiffness: c_p = sqrt((2 lambda + 2 mu)/rho).
  const Material yc = make_material("y", rho, e, nu, PlaneMode::plane_strain, StressLaw::y_compat);
  const double cp_y = std::sqrt((2.0 * lambda + 2.0 * mu) / rho);
  std::printf("y_compat c_p measured %.10e expected %.10e\n", gouge::dilatational_wave_speed(yc), cp_y);
  EXPECT_NEAR(gouge::dilatational_wave_speed(yc), cp_y, 1e-13 * cp_y);
}

TEST(Material, ValidationNamesTheKey) {
  const Material good = make_material("grain", 1150.0, 0.4e9, 0.4, PlaneMode::plane_stress);
  EXPECT_NO_THROW(gouge::validate(good));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();

  for (double rho : {0.0, -1.0, nan, inf}) {
    Material m = good;
    m.density = rho;
    const std::string msg = error_of([&] { gouge::validate(m); });
    EXPECT_CONTAINS(msg, "materials.grain.density");
  }
  for (double e : {0.0, -5.0, nan, inf}) {
    Material m = good;
    m.youngs_modulus = e;
    const std::string msg = error_of([&] { gouge::validate(m); });
    EXPECT_CONTAINS(msg, "materials.grain.youngs_modulus");
  }
  for (double nu : {0.5, 0.6, -1.0, -2.0, nan}) {
    Material m = good;
    m.poisson_ratio = nu;
    const std::string msg = error_of([&] { gouge::validate(m); });
    EXPECT_CONTAINS(msg, "materials.grain.poisson_ratio");
    EXPECT_CONTAINS(msg, "(-1, 0.5)");
  }
  for (double eta : {-1e-3, nan, inf}) {
    Material m = good;
    m.viscosity = eta;
    const std::string msg = error_of([&] { gouge::validate(m); });
    EXPECT_CONTAINS(msg, "materials.grain.viscosity");
  }
  Material edge = good;
  edge.poisson_ratio = 0.4999;
  edge.viscosity = 0.0;
  EXPECT_NO_THROW(gouge::validate(edge));
}

TEST(Material, ParsesNamesAndRejectsUnknownOnes) {
  EXPECT_EQ(gouge::parse_plane_mode("plane_stress", "k"), PlaneMode::plane_stress);
  EXPECT_EQ(gouge::parse_plane_mode("plane_strain", "k"), PlaneMode::plane_strain);
  for (StressLaw law : all_laws) EXPECT_EQ(gouge::parse_stress_law(gouge::stress_law_name(law), "k"), law);
  const std::string a = error_of([] { gouge::parse_plane_mode("plane", "materials.plate.plane_mode"); });
  EXPECT_CONTAINS(a, "materials.plate.plane_mode");
  EXPECT_CONTAINS(a, "'plane'");
  const std::string b = error_of([] { gouge::parse_stress_law("hooke", "materials.plate.law"); });
  EXPECT_CONTAINS(b, "materials.plate.law");
  EXPECT_CONTAINS(b, "munjiza");
}

// The law functions: zero stress and energy at F = I (and for any rotation), U'(J) = g(J), and
// sigma = (1/J) (dW/dF) F^T by central differences of the energy density.
TEST(Constitutive, LawsAreHyperelasticAndStressFreeAtRest) {
  for (StressLaw law : all_laws) {
    const Material m = make_material("m", 1000.0, 1e6, 0.35, PlaneMode::plane_strain, law);
    const LawConstants c = gouge::law_constants(m);
    const Mat2 rest = gouge::cauchy_stress(c, Mat2::identity());
    EXPECT_EQ(gouge::test::fnorm(rest), 0.0);
    EXPECT_EQ(gouge::strain_energy_density(c, Mat2::identity()), 0.0);
    const Mat2 spun = gouge::cauchy_stress(c, Mat2::rotation(0.7));
    EXPECT_LT(gouge::test::fnorm(spun) / 1e6, 1e-15);

    for (double j : {0.6, 0.95, 1.0, 1.3, 2.0}) {
      const double h = 1e-6;
      const double du =
          (gouge::volumetric_energy(law, c.lambda, j + h) - gouge::volumetric_energy(law, c.lambda, j - h)) /
          (2.0 * h);
      const double g = gouge::volumetric_stress(law, c.lambda, j);
      EXPECT_NEAR(du, g, 1e-7 * c.lambda) << gouge::stress_law_name(law) << " J = " << j;
      EXPECT_NEAR(g, gouge::test::reference_g(law, c.lambda, j), 1e-14 * c.lambda);
    }

    const Mat2 f{1.21, 0.17, -0.08, 0.87};
    const double jf = det(f);
    const double h = 1e-6;
    double p[4];
    for (int k = 0; k < 4; ++k) {
      Mat2 fp = f, fm = f;
      component(fp, k) += h;
      component(fm, k) -= h;
      p[k] = (gouge::strain_energy_density(c, fp) - gouge::strain_energy_density(c, fm)) / (2.0 * h);
    }
    const Mat2 piola{p[0], p[1], p[2], p[3]};
    const Mat2 from_energy = (1.0 / jf) * (piola * transpose(f));
    const Mat2 sigma = gouge::cauchy_stress(c, f);
    const Mat2 expected = gouge::test::reference_stress(law, c.mu, c.lambda, f);
    std::printf("%s: sigma_xx measured %.10e expected %.10e (from dW/dF %.10e)\n",
                gouge::stress_law_name(law), sigma.xx, expected.xx, from_energy.xx);
    EXPECT_LT(gouge::test::fnorm(sigma - expected), 1e-13 * gouge::test::fnorm(expected));
    EXPECT_LT(gouge::test::fnorm(sigma - from_energy), 1e-7 * gouge::test::fnorm(expected));
  }
}

}  // namespace
