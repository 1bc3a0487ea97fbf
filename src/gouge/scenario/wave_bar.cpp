#include "gouge/scenario/wave_bar.hpp"

#include <fmt/format.h>
#include <cmath>
#include <limits>
#include <numbers>

#include "gouge/core/error.hpp"
#include "gouge/mesh/generators.hpp"
#include "gouge/solver/time_step.hpp"

namespace gouge {

namespace {

class WaveBar final : public Case {
 public:
  explicit WaveBar(const WaveBarParams& p) : p_(p) {
    if (p.nx < 2 || p.ny < 1) fail("model.nx = {}, model.ny = {}: need nx >= 2 and ny >= 1", p.nx, p.ny);
    if (p.length <= 0.0 || p.width <= 0.0) fail("model.length and model.width must be > 0");
    if (!(p.stations[0] >= 0.0 && p.stations[0] < p.stations[1] && p.stations[1] <= 1.0)) {
      fail("model.stations = [{}, {}]: need 0 <= first < second <= 1", p.stations[0], p.stations[1]);
    }
    Material m = p.material;
    m.name = "bar";
    model.materials.push_back(m);
    model.thickness = p.thickness;
    model.mesh.add_body("bar", BodyKind::block, 0, rectangle_tri3(p.length, p.width, p.nx, p.ny));
    model.constraints.push_back({"drive", model.mesh.node_sets.at("bar.left"), true, false, 0.0, 0.0});
    model.prepare();

    const double stable = element_stable_time_step(model).dt;
    if (p.dt > 0.0) {
      if (p.dt > stable) {
        fail("time.dt = {:.4g} s: above the stable limit {:.4g} s ({})", p.dt, stable,
             element_stable_time_step(model).limited_by);
      }
      dt = p.dt;
    } else {
      dt = p.safety * stable;
    }
    const double hx = p.length / p.nx;
    wave_speed_ = std::sqrt(m.youngs_modulus / m.density);
    pulse_duration_ = p.pulse_duration > 0.0 ? p.pulse_duration : 50.0 * hx / wave_speed_;
    const double duration = p.duration > 0.0 ? p.duration : 0.9 * p.length / wave_speed_ + pulse_duration_;
    total_steps = static_cast<std::uint64_t>(std::ceil(duration / dt));
    record_every = p.record_every;

    for (int k = 0; k < 2; ++k) {
      const Vec2 target{p.stations[k] * p.length, 0.5 * p.width};
      double best = std::numeric_limits<double>::infinity();
      for (Index i = 0; i < model.mesh.node_count(); ++i) {
        const Vec2 d = model.mesh.reference(i) - target;
        if (dot(d, d) < best) {
          best = dot(d, d);
          station_[k] = i;
        }
      }
      station_x_[k] = model.mesh.x0[station_[k]];
    }
  }

  std::string name() const override { return "wave_bar"; }
  std::string description() const override {
    return fmt::format(
        "wave in a {} m x {} m plane-stress strip ({} x {} cells), c = sqrt(E/rho) = {:.4g} m/s", p_.length,
        p_.width, p_.nx, p_.ny, wave_speed_);
  }

  void before_step(Stepper& stepper, const State& state) override {
    const double t = state.time + 0.5 * dt;  // velocity applies over the half step
    const double v =
        t < pulse_duration_ ? p_.pulse_velocity * std::sin(std::numbers::pi * t / pulse_duration_) : 0.0;
    stepper.set_velocity("drive", v, 0.0);
  }

  std::vector<std::string> phase_names() const override { return {"pulse", "propagate"}; }
  std::string phase(const State& state) const override {
    return state.time < pulse_duration_ ? "pulse" : "propagate";
  }

  std::vector<SeriesSpec> extra_series() const override {
    return {{"station_vx", "m/s", "x-velocity at the two stations", 2},
            {"station_x0", "m", "reference x of the two stations", 2}};
  }

  void record_extra(const State& state, const Stepper& /*stepper*/,
                    std::vector<std::vector<double>>& values) override {
    values[0] = {state.vx[station_[0]], state.vx[station_[1]]};
    values[1] = {station_x_[0], station_x_[1]};
    for (int k = 0; k < 2; ++k) {
      // Half-step velocity belongs to t - dt/2.
      history_t_[k].push_back(state.time - 0.5 * dt);
      history_v_[k].push_back(state.vx[station_[k]]);
    }
  }

  std::vector<CheckResult> finish(const State& /*state*/) override {
    // Arrival time: first time the station velocity reaches half the pulse peak (linear interpolation).
    double arrival[2];
    for (int k = 0; k < 2; ++k) {
      arrival[k] = std::numeric_limits<double>::quiet_NaN();
      const double half = 0.5 * p_.pulse_velocity;
      for (std::size_t i = 1; i < history_v_[k].size(); ++i) {
        if (history_v_[k][i] >= half && history_v_[k][i - 1] < half) {
          const double w = (half - history_v_[k][i - 1]) / (history_v_[k][i] - history_v_[k][i - 1]);
          arrival[k] = history_t_[k][i - 1] + w * (history_t_[k][i] - history_t_[k][i - 1]);
          break;
        }
      }
    }
    const double measured = (station_x_[1] - station_x_[0]) / (arrival[1] - arrival[0]);
    return {{"wave speed between the stations", "m/s", measured, wave_speed_, 0.02}};
  }

 private:
  WaveBarParams p_;
  double wave_speed_ = 0.0;
  double pulse_duration_ = 0.0;
  Index station_[2] = {0, 0};
  double station_x_[2] = {0.0, 0.0};
  std::vector<double> history_t_[2], history_v_[2];
};

}  // namespace

std::unique_ptr<Case> make_wave_bar(const WaveBarParams& params) {
  return std::make_unique<WaveBar>(params);
}

}  // namespace gouge
