// Elastic wave speeds (PHYSICS.md 7.3). A smooth velocity pulse v(t) = V sin^2(pi t/T), t < T, is
// prescribed on the left end of a strip; the arrival time of the pulse's leading half amplitude
// at two stations gives the speed as (distance between the stations)/(difference of the times).
// - Thin plane-stress strip, L/W = 50, lateral faces free: the bar speed c = sqrt(E/rho), within
//   2 % (long waves: the pulse is 5 W long, 40 elements per pulse length).
// - Laterally unbounded plate, represented by rollers on the lateral faces (a plane wave in an
//   infinitely wide plate has no lateral motion for P and no x motion for S): the P front at
//   c_p = sqrt(E/(rho (1 - nu^2))) in plane stress and sqrt((lambda + 2 mu)/rho) in plane strain,
//   the S front at c_s = sqrt(mu/rho), within 3 %.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "../support/continuum.hpp"
#include "gouge/mesh/generators.hpp"
#include "gouge/solver/time_step.hpp"

namespace {

using gouge::BodyMesh;
using gouge::Index;
using gouge::Model;
using gouge::PlaneMode;
using gouge::State;
using gouge::Stepper;

constexpr double youngs = 1e7, poisson = 0.3, density = 1000.0, thickness = 0.01;

enum class Wave { bar, p_wave, s_wave };

struct Flight {
  double speed = 0.0;
  double t1 = 0.0, t2 = 0.0;
};

// Time at which the station's mean velocity component first reaches half of its peak, by linear
// interpolation between half steps (velocities live at t_{n+1/2}).
double half_amplitude_time(const std::vector<double>& t, const std::vector<double>& v) {
  double peak = 0.0;
  for (double x : v) peak = std::max(peak, x);
  for (std::size_t k = 1; k < v.size(); ++k) {
    if (v[k] >= 0.5 * peak) return t[k - 1] + (t[k] - t[k - 1]) * (0.5 * peak - v[k - 1]) / (v[k] - v[k - 1]);
  }
  return NAN;
}

// nx x ny cells of 3-node triangles, or nx/2 x ny/2 composite elements on the same nodes.
Flight time_of_flight(bool composite, Wave wave, PlaneMode mode, double length, double width, int nx, int ny,
                      double pulse_length, double x1, double x2, double expected_speed) {
  const gouge::test::SingleThread serial;
  const BodyMesh body = composite ? gouge::rectangle_tri6(length, width, nx / 2, ny / 2)
                                  : gouge::rectangle_tri3(length, width, nx, ny);
  Model model = gouge::test::one_body_model(
      body, gouge::test::make_material("m", density, youngs, poisson, mode), thickness);
  const double period = pulse_length / expected_speed;
  const double amplitude = 1e-3;
  const bool shear = wave == Wave::s_wave;
  model.constraints.push_back(gouge::test::fix("drive", body.node_sets.at("left"), true, true));
  if (wave == Wave::p_wave) {
    model.constraints.push_back(gouge::test::fix("rollers_bottom", body.node_sets.at("bottom"), false, true));
    model.constraints.push_back(gouge::test::fix("rollers_top", body.node_sets.at("top"), false, true));
  } else if (wave == Wave::s_wave) {
    model.constraints.push_back(gouge::test::fix("rollers_bottom", body.node_sets.at("bottom"), true, false));
    model.constraints.push_back(gouge::test::fix("rollers_top", body.node_sets.at("top"), true, false));
  }
  model.prepare();
  State s = State::at_rest(model);
  const double dt = 0.5 * gouge::element_stable_time_step(model).dt;
  Stepper st(model, s, dt);

  // Station columns: the nodes whose reference x is nearest x1 and x2.
  std::vector<Index> station[2];
  const double h = length / nx;
  for (Index v = 0; v < model.mesh.node_count(); ++v) {
    for (int k = 0; k < 2; ++k) {
      if (std::abs(model.mesh.x0[v] - (k == 0 ? x1 : x2)) < 0.25 * h) station[k].push_back(v);
    }
  }
  // Run until the pulse has passed the far station, before any reflection from the far end returns.
  const double t_end = (x2 + pulse_length) / expected_speed + period;
  EXPECT_LT(t_end, (2.0 * length - x2) / expected_speed);
  std::vector<double> times, v1, v2;
  while (s.time < t_end) {
    const double t = s.time;  // the step computes v at t + dt/2 for the drive at that time
    const double tm = t + 0.5 * dt;
    const double drive =
        tm < period ? amplitude * std::pow(std::sin(std::numbers::pi * tm / period), 2) : 0.0;
    st.set_velocity("drive", shear ? 0.0 : drive, shear ? drive : 0.0);
    st.step();
    times.push_back(tm);
    double m[2] = {0.0, 0.0};
    for (int k = 0; k < 2; ++k) {
      for (Index v : station[k]) m[k] += (shear ? s.vy[v] : s.vx[v]) / static_cast<double>(station[k].size());
    }
    v1.push_back(m[0]);
    v2.push_back(m[1]);
  }
  Flight f;
  f.t1 = half_amplitude_time(times, v1);
  f.t2 = half_amplitude_time(times, v2);
  f.speed = (x2 - x1) / (f.t2 - f.t1);
  return f;
}

TEST(WaveSpeed, ThinBarTravelsAtTheBarSpeed) {
  const double c = std::sqrt(youngs / density);
  // L = 50 W, h = W/8: the pulse (5 W long) spans 40 elements.
  const Flight f =
      time_of_flight(false, Wave::bar, PlaneMode::plane_stress, 50.0, 1.0, 400, 8, 5.0, 10.0, 40.0, c);
  std::printf(
      "thin bar, plane stress: c measured %.6f m/s expected sqrt(E/rho) = %.6f m/s (rel. error %.2e; "
      "half-amplitude arrivals %.6f s, %.6f s)\n",
      f.speed, c, std::abs(f.speed - c) / c, f.t1, f.t2);
  EXPECT_NEAR(f.speed, c, 0.02 * c);
}

TEST(WaveSpeed, CompositeThinBarTravelsAtTheBarSpeed) {
  const double c = std::sqrt(youngs / density);
  const Flight f =
      time_of_flight(true, Wave::bar, PlaneMode::plane_stress, 50.0, 1.0, 400, 8, 5.0, 10.0, 40.0, c);
  std::printf(
      "composite thin bar, plane stress: c measured %.6f m/s expected sqrt(E/rho) = %.6f m/s (rel. error "
      "%.2e)\n",
      f.speed, c, std::abs(f.speed - c) / c);
  EXPECT_NEAR(f.speed, c, 0.02 * c);
}

TEST(WaveSpeed, PlaneStressPAndSFronts) {
  const double mu = youngs / (2.0 * (1.0 + poisson));
  const double cp = std::sqrt(youngs / (density * (1.0 - poisson * poisson)));
  const double cs = std::sqrt(mu / density);
  // h = 0.125 m; pulses 20 elements long (2.5 m); stations 8 m apart.
  const Flight p =
      time_of_flight(false, Wave::p_wave, PlaneMode::plane_stress, 16.0, 1.0, 128, 8, 2.5, 4.0, 12.0, cp);
  std::printf(
      "plane stress P front: c_p measured %.6f m/s expected sqrt(E/(rho(1 - nu^2))) = %.6f m/s (rel. error "
      "%.2e)\n",
      p.speed, cp, std::abs(p.speed - cp) / cp);
  EXPECT_NEAR(p.speed, cp, 0.03 * cp);
  const Flight s =
      time_of_flight(false, Wave::s_wave, PlaneMode::plane_stress, 16.0, 1.0, 128, 8, 2.5, 4.0, 12.0, cs);
  std::printf("S front: c_s measured %.6f m/s expected sqrt(mu/rho) = %.6f m/s (rel. error %.2e)\n", s.speed,
              cs, std::abs(s.speed - cs) / cs);
  EXPECT_NEAR(s.speed, cs, 0.03 * cs);
}

TEST(WaveSpeed, PlaneStrainPFront) {
  const double mu = youngs / (2.0 * (1.0 + poisson));
  const double lambda = youngs * poisson / ((1.0 + poisson) * (1.0 - 2.0 * poisson));
  const double cp = std::sqrt((lambda + 2.0 * mu) / density);
  const Flight p =
      time_of_flight(false, Wave::p_wave, PlaneMode::plane_strain, 16.0, 1.0, 128, 8, 2.5, 4.0, 12.0, cp);
  std::printf(
      "plane strain P front: c_p measured %.6f m/s expected sqrt((lambda + 2 mu)/rho) = %.6f m/s (rel. error "
      "%.2e)\n",
      p.speed, cp, std::abs(p.speed - cp) / cp);
  EXPECT_NEAR(p.speed, cp, 0.03 * cp);
}

}  // namespace
