// Energy conservation and dissipation bookkeeping (PHYSICS.md 1.1, 1.3, 7.3). The fundamental
// longitudinal mode of a free-free plane-stress bar (L = 10 W) is started with the velocity field
// v_x = V cos(pi x/L) and run for 100 periods (period 2L/c, c = sqrt(E/rho)) at 0.5 of the stable
// time step:
// - undamped, the total energy (kinetic from step-averaged velocities + strain) stays within 0.1 %
//   of its initial value, for 3-node and composite elements;
// - with mass-proportional damping, and separately with element viscosity eta D, the energy lost
//   equals the dissipation booked in the ledger within 1 % (the balance residual is below 1 % of
//   the loss).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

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
constexpr double length = 10.0, width = 1.0, amplitude = 1e-3;

struct EnergyRun {
  double e0 = 0.0;
  double worst_drift = 0.0;  // max |E - E0| / E0
  double final_total = 0.0;
  double dissipated = 0.0;  // ledger: damping + viscous
  double residual = 0.0;    // balance residual at the end
  double periods = 0.0;
};

EnergyRun run_bar(bool composite, double alpha, double eta) {
  const gouge::test::SingleThread serial;
  const BodyMesh body =
      composite ? gouge::rectangle_tri6(length, width, 20, 2) : gouge::rectangle_tri3(length, width, 40, 4);
  Model model = gouge::test::one_body_model(
      body,
      gouge::test::make_material("m", density, youngs, poisson, PlaneMode::plane_stress,
                                 gouge::StressLaw::munjiza, eta),
      thickness);
  model.prepare();
  State s = State::at_rest(model);
  for (Index v = 0; v < model.mesh.node_count(); ++v) {
    s.vx[v] = amplitude * std::cos(std::numbers::pi * model.mesh.x0[v] / length);
  }
  const double dt = 0.5 * gouge::element_stable_time_step(model).dt;
  Stepper st(model, s, dt);
  st.set_mass_damping(alpha);
  const double period = 2.0 * length / std::sqrt(youngs / density);
  const auto steps = static_cast<long>(std::ceil(100.0 * period / dt));
  EnergyRun r;
  r.periods = static_cast<double>(steps) * dt / period;
  for (long n = 0; n <= steps; ++n) {
    const bool sample = n % 10 == 0 || n == steps;
    st.step(sample);
    if (!sample) continue;
    const gouge::EnergySample& e = st.last_sample();
    if (n == 0) r.e0 = e.total();
    r.worst_drift = std::max(r.worst_drift, std::abs(e.total() - r.e0) / r.e0);
    r.final_total = e.total();
    r.dissipated = e.ledger.damping_dissipation + e.ledger.viscous_dissipation;
    r.residual = e.balance_residual;
  }
  return r;
}

void undamped(bool composite) {
  const EnergyRun r = run_bar(composite, 0.0, 0.0);
  std::printf("%s bar, undamped, %.1f periods: max |E - E0|/E0 measured %.3e expected < 1e-3 (E0 = %.6e J)\n",
              composite ? "composite" : "3-node", r.periods, r.worst_drift, r.e0);
  EXPECT_LT(r.worst_drift, 1e-3);
}

TEST(Energy, ThreeNodeBarConservesEnergyOver100Periods) {
  undamped(false);
}
TEST(Energy, CompositeBarConservesEnergyOver100Periods) {
  undamped(true);
}

void damped(bool composite, double alpha, double eta) {
  const EnergyRun r = run_bar(composite, alpha, eta);
  const double loss = r.e0 - r.final_total;
  std::printf(
      "%s bar, alpha = %g 1/s, eta = %g Pa s, %.1f periods: energy lost %.6e J, dissipation booked %.6e J "
      "(balance residual %.3e of the loss, expected < 1e-2; %.0f %% of E0 lost)\n",
      composite ? "composite" : "3-node", alpha, eta, r.periods, loss, r.dissipated,
      std::abs(r.residual) / loss, 100.0 * loss / r.e0);
  EXPECT_GT(loss, 0.3 * r.e0);  // the damping is strong enough for the check to mean something
  EXPECT_NEAR(r.dissipated, loss, 0.01 * loss);
  EXPECT_LT(std::abs(r.residual), 0.01 * loss);
}

// Mass damping: the mode's energy decays as exp(-alpha t); alpha = 0.05 1/s removes ~60 % in 20 s.
TEST(Energy, MassDampingDissipationAccountsForTheLoss) {
  damped(false, 0.05, 0.0);
  damped(true, 0.05, 0.0);
}

// Element viscosity: the mode's energy decays at about eta omega^2/E; eta = 500 Pa s removes ~60 %.
TEST(Energy, ViscousDissipationAccountsForTheLoss) {
  damped(false, 0.0, 500.0);
  damped(true, 0.0, 500.0);
}

}  // namespace
