// Shared helpers of the continuum tests (material, element kernels, stepper, verification): the
// analytic stress laws of PHYSICS.md 2.2 written out independently of the code under test, a
// one-body Model builder, a dynamic-relaxation driver (Underwood's adaptive mass damping,
// PHYSICS.md 1.3) for static solutions, and small measuring aids.
#pragma once

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "errors.hpp"
#include "gouge/core/error.hpp"
#include "gouge/core/vec2.hpp"
#include "gouge/material/material.hpp"
#include "gouge/mesh/mesh.hpp"
#include "gouge/solver/model.hpp"
#include "gouge/solver/state.hpp"
#include "gouge/solver/stepper.hpp"

namespace gouge::test {

// Runs the kernels on one thread for the lifetime of the guard. The verification meshes are small
// (hundreds to a few thousand elements) and are stepped tens of thousands of times; there the
// OpenMP synchronisation of every colour batch costs more than the work, and on a loaded 2-core
// machine (ctest -j2) two threads per test made the suite about 25 times slower in CPU time.
// Element forces do not depend on the thread count (colouring), so the results are the same.
class SingleThread {
 public:
  SingleThread() : previous_(omp_get_max_threads()) { omp_set_num_threads(1); }
  ~SingleThread() { omp_set_num_threads(previous_); }
  SingleThread(const SingleThread&) = delete;
  SingleThread& operator=(const SingleThread&) = delete;

 private:
  int previous_;
};

// ---- analytic constants and laws (PHYSICS.md 2.2, 2.3), independent of material.cpp ----

inline double lame_mu(double e, double nu) {
  return e / (2.0 * (1.0 + nu));
}
inline double lame_lambda_3d(double e, double nu) {
  return e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
}
// The lambda of the 2D law: 3D lambda in plane strain, E nu / (1 - nu^2) in plane stress.
inline double lame_lambda_2d(double e, double nu, PlaneMode mode) {
  return mode == PlaneMode::plane_strain ? lame_lambda_3d(e, nu) : e * nu / (1.0 - nu * nu);
}

// Volumetric stress g(J) of each law for the law's lambda.
inline double reference_g(StressLaw law, double lambda, double j) {
  switch (law) {
    case StressLaw::munjiza:
      return 0.5 * lambda * (j - 1.0 / j);
    case StressLaw::y_compat:
      return lambda * (j - 1.0 / j);
    case StressLaw::neo_hookean:
      return lambda * std::log(j) / j;
  }
  return 0.0;
}

// sigma = (mu/J)(F F^T - I) + g(J) I, written out component by component.
inline Mat2 reference_stress(StressLaw law, double mu, double lambda, const Mat2& f) {
  const double j = f.xx * f.yy - f.xy * f.yx;
  const double bxx = f.xx * f.xx + f.xy * f.xy;
  const double bxy = f.xx * f.yx + f.xy * f.yy;
  const double byy = f.yx * f.yx + f.yy * f.yy;
  const double g = reference_g(law, lambda, j);
  return {mu / j * (bxx - 1.0) + g, mu / j * bxy, mu / j * bxy, mu / j * (byy - 1.0) + g};
}

// Frobenius norm of a 2x2 tensor.
inline double fnorm(const Mat2& a) {
  return std::sqrt(a.xx * a.xx + a.xy * a.xy + a.yx * a.yx + a.yy * a.yy);
}

inline Material make_material(const std::string& name, double density, double e, double nu, PlaneMode mode,
                              StressLaw law = StressLaw::munjiza, double viscosity = 0.0) {
  Material m;
  m.name = name;
  m.density = density;
  m.youngs_modulus = e;
  m.poisson_ratio = nu;
  m.plane_mode = mode;
  m.law = law;
  m.viscosity = viscosity;
  return m;
}

// A model of one body named "body" (node and edge sets "body.<set>"), not yet prepared.
inline Model one_body_model(const BodyMesh& body, const Material& material, double thickness) {
  Model m;
  m.materials.push_back(material);
  m.thickness = thickness;
  m.mesh.add_body("body", BodyKind::block, 0, body);
  return m;
}

inline VelocityConstraint fix(const std::string& name, std::vector<Index> nodes, bool x, bool y,
                              double vx = 0.0, double vy = 0.0) {
  VelocityConstraint c;
  c.name = name;
  c.nodes = std::move(nodes);
  c.constrain_x = x;
  c.constrain_y = y;
  c.vx = vx;
  c.vy = vy;
  return c;
}

// Bit 0: x prescribed, bit 1: y prescribed, per node.
inline std::vector<std::uint8_t> constrained_mask(const Model& model) {
  std::vector<std::uint8_t> mask(model.mesh.node_count(), 0);
  for (const VelocityConstraint& c : model.constraints) {
    for (Index v : c.nodes)
      mask[v] |= static_cast<std::uint8_t>((c.constrain_x ? 1 : 0) | (c.constrain_y ? 2 : 0));
  }
  return mask;
}

// ---- dynamic relaxation ----

struct RelaxOptions {
  std::uint64_t max_steps = 100000;
  std::uint64_t check_every = 50;
  // Stop when the largest out-of-balance force on a free component is below this (N).
  double force_tolerance = 0.0;
  // Optional quantity of interest (e.g. a displacement) and the relative accuracy wanted for it.
  // When set, relaxation also requires the estimated remaining change of the monitor, from the
  // geometric decay of its changes between checks (d r/(1 - r), r = d_k/d_{k-1}), to be below
  // monitor_tolerance |monitor| at three checks in a row; the force criterion still applies.
  std::function<double()> monitor;
  double monitor_tolerance = 0.0;
};

struct RelaxResult {
  std::uint64_t steps = 0;
  double residual = 0.0;  // largest out-of-balance force on a free component at the end (N)
  bool converged = false;
};

// Relaxes to the static solution with mass damping alpha = 2 omega, omega^2 the Rayleigh quotient
// of the last position increment, -(du . df_int)/(du . M du) (Underwood 1983, PHYSICS.md 1.3), so
// that the slowest mode still present is damped near critically. The out-of-balance force of a
// free component is m [(v^{n+1/2} - v^{n-1/2})/dt + alpha vbar], which the leap-frog update makes
// equal to the total force on it.
inline RelaxResult relax(const Model& model, State& state, Stepper& stepper, const RelaxOptions& opt) {
  const Index n = model.mesh.node_count();
  const std::vector<std::uint8_t> mask = constrained_mask(model);
  const double dt = stepper.dt();
  std::vector<double> fx_prev(n), fy_prev(n), dux(n), duy(n), vx_old(n), vy_old(n);
  RelaxResult r;
  bool have_increment = false;
  double m_prev = opt.monitor ? opt.monitor() : 0.0, d_prev = 0.0;
  int settled = 0;
  double alpha = stepper.mass_damping();
  for (std::uint64_t k = 1; k <= opt.max_steps; ++k) {
    const bool check = k % opt.check_every == 0;
    if (check) {
      vx_old = state.vx;
      vy_old = state.vy;
    }
    stepper.step();
    ++r.steps;
    const auto& fx = stepper.force_x();
    const auto& fy = stepper.force_y();
    if (have_increment) {
      double num = 0.0, den = 0.0;
      for (Index i = 0; i < n; ++i) {
        if (!(mask[i] & 1)) {
          num -= dux[i] * (fx[i] - fx_prev[i]);
          den += model.mass[i] * dux[i] * dux[i];
        }
        if (!(mask[i] & 2)) {
          num -= duy[i] * (fy[i] - fy_prev[i]);
          den += model.mass[i] * duy[i] * duy[i];
        }
      }
      if (den > 0.0 && num > 0.0) {
        alpha = std::min(2.0 * std::sqrt(num / den), 1.0 / dt);
      }
    }
    if (check) {
      double worst = 0.0;
      for (Index i = 0; i < n; ++i) {
        const double m = model.mass[i];
        if (!(mask[i] & 1)) {
          const double f =
              m * ((state.vx[i] - vx_old[i]) / dt + 0.5 * stepper.mass_damping() * (state.vx[i] + vx_old[i]));
          worst = std::isfinite(f) ? std::max(worst, std::abs(f)) : f;
        }
        if (!(mask[i] & 2)) {
          const double f =
              m * ((state.vy[i] - vy_old[i]) / dt + 0.5 * stepper.mass_damping() * (state.vy[i] + vy_old[i]));
          worst = std::isfinite(f) ? std::max(worst, std::abs(f)) : f;
        }
      }
      r.residual = worst;
      if (!std::isfinite(worst)) break;
      bool monitor_ok = true;
      if (opt.monitor) {
        const double m = opt.monitor();
        const double d = std::abs(m - m_prev);
        const double ratio = d_prev > 0.0 ? d / d_prev : 1.0;
        const double remaining = ratio < 1.0 ? d * ratio / (1.0 - ratio) : INFINITY;
        settled =
            remaining < opt.monitor_tolerance * std::abs(m) || d <= 1e-14 * std::abs(m) ? settled + 1 : 0;
        monitor_ok = settled >= 3;
        m_prev = m;
        d_prev = d;
      }
      if (worst < opt.force_tolerance && monitor_ok) {
        r.converged = true;
        break;
      }
    }
    stepper.set_mass_damping(alpha);
    // Increment of this step and the forces at its start, for the next Rayleigh quotient.
    for (Index i = 0; i < n; ++i) {
      dux[i] = dt * state.vx[i];
      duy[i] = dt * state.vy[i];
    }
    fx_prev = fx;
    fy_prev = fy;
    have_increment = true;
  }
  return r;
}

}  // namespace gouge::test
