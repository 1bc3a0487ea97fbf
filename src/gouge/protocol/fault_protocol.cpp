#include "gouge/protocol/fault_protocol.hpp"

#include <algorithm>
#include <cmath>

#include "gouge/core/error.hpp"
#include "gouge/core/log.hpp"

namespace gouge {

const char* phase_name(Phase p) {
  switch (p) {
    case Phase::consolidate:
      return "consolidate";
    case Phase::load:
      return "load";
    case Phase::relax:
      return "relax";
    case Phase::shear:
      return "shear";
    case Phase::done:
      return "done";
  }
  return "?";
}

FaultProtocol::FaultProtocol(const ProtocolParams& p, double bar_length, double thickness)
    : p_(p), length_(bar_length), thickness_(thickness) {
  if (p_.consolidation_stress <= 0.0) p_.consolidation_stress = p_.normal_load;
}

double FaultProtocol::applied_force(double time) const {
  double stress = p_.normal_load;
  if (phase_ == Phase::load && p_.load_ramp_time > 0.0) {
    const double f = std::clamp((time - phase_start_) / p_.load_ramp_time, 0.0, 1.0);
    stress = start_stress_ + (p_.normal_load - start_stress_) * f;
  }
  return stress * length_ * thickness_;  // pushes the bottom bar up, towards the gouge
}

void FaultProtocol::apply(Stepper& stepper, double time) const {
  if (p_.composite_every > 1) {
    const bool before_shear = phase_ == Phase::consolidate || phase_ == Phase::load || phase_ == Phase::relax;
    stepper.set_composite_every(p_.composite_from_shear && before_shear ? 1 : p_.composite_every);
  }
  switch (phase_) {
    case Phase::consolidate:
      stepper.set_mass_damping(p_.consolidation_damping);
      stepper.set_group_axis("top_bar", 0, 0.0);
      stepper.set_group_axis("bottom_bar", 0, 0.0);
      set_consolidation_speed(stepper, time - phase_start_);
      break;
    case Phase::load:
    case Phase::relax:
      stepper.set_mass_damping(phase_ == Phase::load ? p_.consolidation_damping : p_.relax_damping);
      stepper.set_group_axis("top_bar", 0, 0.0);
      stepper.set_group_axis("top_bar", 1, 0.0);
      stepper.set_group_axis("bottom_bar", 0, 0.0);
      stepper.set_group_axis("bottom_bar", 1, std::nullopt);
      break;
    case Phase::shear:
    case Phase::done:
      stepper.set_mass_damping(p_.shear_damping);
      stepper.set_group_axis("top_bar", 0, p_.shear_velocity);
      stepper.set_group_axis("top_bar", 1, 0.0);
      stepper.set_group_axis("bottom_bar", 0, 0.0);
      stepper.set_group_axis("bottom_bar", 1, std::nullopt);
      break;
  }
}

void FaultProtocol::set_consolidation_speed(Stepper& stepper, double elapsed) const {
  const double ramp =
      p_.consolidation_ramp_time > 0.0 ? std::min(1.0, (elapsed + 1e-300) / p_.consolidation_ramp_time) : 1.0;
  const double v = 0.5 * p_.consolidation_velocity * ramp;
  stepper.set_group_axis("top_bar", 1, -v);
  stepper.set_group_axis("bottom_bar", 1, v);
}

void FaultProtocol::enter(Phase next, Stepper& stepper, const State& state, const std::string& reason) {
  logger()->info("phase '{}' ended at t = {:.6g} s (step {}): {}", phase_name(phase_), state.time, state.step,
                 reason);
  if (phase_ == Phase::consolidate) {
    start_stress_ = top_stress_;
    record_.consolidation_stress = top_stress_;
  }
  if (phase_ == Phase::relax) record_.relaxed_load = -stepper.group_load("bottom_bar").y;
  phase_ = next;
  phase_start_ = state.time;
  if (next == Phase::shear) shear_start_ = state.time;
  if (next != Phase::done) logger()->info("phase '{}' begins", phase_name(next));
  if (next == Phase::shear && p_.composite_every > 1 && p_.composite_from_shear) {
    logger()->info(
        "multi-rate plates from now on: the composite elements' forces every {} steps "
        "(time.composite_every, time.composite_from = \"shear\")",
        p_.composite_every);
  }
  apply(stepper, state.time);
  stepper.set_group_force("bottom_bar",
                          {0.0, phase_ == Phase::consolidate ? 0.0 : applied_force(state.time)});
}

void FaultProtocol::before_step(Stepper& stepper, const State& state) {
  if (phase_ == Phase::done) return;
  const double t = state.time;
  const double elapsed = t - phase_start_;
  if (state.step % 100 == 0 && state.step > 0) {
    top_stress_ = -stepper.reaction("top_bar").y / (length_ * thickness_);
  }
  if (phase_ != Phase::consolidate) stepper.set_group_force("bottom_bar", {0.0, applied_force(t)});
  const bool window = state.step % p_.relax_window == 0;
  double ke = 0.0;
  if (window && phase_ != Phase::shear) {
    ke = stepper.kinetic_energy_half_step();
    ke_peak_ = std::max(ke_peak_, ke);
  }
  switch (phase_) {
    case Phase::consolidate:
      if (elapsed < p_.consolidation_ramp_time + 2.0 * stepper.dt())
        set_consolidation_speed(stepper, elapsed);
      if (state.step > 0 && state.step % 100 == 0 && top_stress_ >= p_.consolidation_stress) {
        enter(Phase::load, stepper, state,
              fmt::format("normal stress on the top bar {:.4g} Pa reached the target {:.4g} Pa", top_stress_,
                          p_.consolidation_stress));
      } else if (elapsed > p_.max_consolidation_time) {
        fail(
            "consolidation did not reach protocol.consolidation_stress = {:.4g} Pa within "
            "protocol.max_consolidation_time = {} s (normal stress {:.4g} Pa); raise the time or the "
            "velocity",
            p_.consolidation_stress, p_.max_consolidation_time, top_stress_);
      }
      break;
    case Phase::load:
      if (elapsed >= p_.load_ramp_time) {
        enter(
            Phase::relax, stepper, state,
            fmt::format("normal load ramped to P = {:.4g} Pa over {} s", p_.normal_load, p_.load_ramp_time));
        ke_window_ = -1.0;
      }
      break;
    case Phase::relax:
      if (window) {
        if (ke_window_ >= 0.0) {
          // Levelled off: below `fraction` of the peak, and changing by less than `tolerance` of
          // that level over the window (an absolute test, so that numerical noise on a kinetic
          // energy near zero does not keep the relaxation going).
          const double level = p_.relax_fraction * ke_peak_;
          const double change = std::abs(ke - ke_window_);
          if (ke < level && change < p_.relax_tolerance * level) {
            enter(Phase::shear, stepper, state,
                  fmt::format(
                      "kinetic energy {:.3e} J is {:.2e} of its peak {:.3e} J (< {}) and changed by {:.2e} J "
                      "over {} steps (< {} x {:.2e} J)",
                      ke, ke / ke_peak_, ke_peak_, p_.relax_fraction, change, p_.relax_window,
                      p_.relax_tolerance, level));
            break;
          }
        }
        ke_window_ = ke;
        window_step_ = state.step;
      }
      if (elapsed >= p_.relax_max_time) {
        enter(Phase::shear, stepper, state,
              fmt::format(
                  "time limit protocol.relax_max_time = {} s reached before the kinetic-energy criterion "
                  "held (last kinetic energy {:.3e} J, peak {:.3e} J)",
                  p_.relax_max_time, ke_window_, ke_peak_));
      }
      break;
    case Phase::shear:
      // The duration first, so that the step at which the shear ends is not in the sums: a finished
      // run extended later (restore) adds that step's load once, when it steps it.
      if (elapsed >= p_.shear_duration) {
        enter(Phase::done, stepper, state,
              fmt::format("sheared for protocol.shear_duration = {} s ({:.4g} m at V = {} m/s)",
                          p_.shear_duration, p_.shear_duration * p_.shear_velocity, p_.shear_velocity));
        break;
      }
      if (state.step > 0 && !skip_shear_sum_) {
        record_.shear_load_sum += -stepper.group_load("bottom_bar").y;
        record_.shear_applied_sum += applied_force(t);
        record_.shear_steps += 1;
      }
      skip_shear_sum_ = false;
      break;
    case Phase::done:
      break;
  }
}

double FaultProtocol::shear_time(const State& state) const {
  return phase_ == Phase::shear || phase_ == Phase::done ? state.time - shear_start_ : 0.0;
}

std::uint64_t FaultProtocol::estimated_steps(double dt, double consolidation_distance) const {
  const double t = consolidation_distance / p_.consolidation_velocity + p_.load_ramp_time +
                   0.5 * p_.relax_max_time + p_.shear_duration;
  return static_cast<std::uint64_t>(t / dt);
}

std::uint64_t FaultProtocol::remaining_steps(double time, double dt, double consolidation_distance) const {
  const double elapsed = time - phase_start_;
  const double consolidation = consolidation_distance / p_.consolidation_velocity;
  const double relax = 0.5 * p_.relax_max_time;
  double left = 0.0;
  switch (phase_) {
    case Phase::consolidate:
      left = std::max(consolidation - elapsed, 0.0) + p_.load_ramp_time + relax + p_.shear_duration;
      break;
    case Phase::load:
      left = std::max(p_.load_ramp_time - elapsed, 0.0) + relax + p_.shear_duration;
      break;
    case Phase::relax:
      left = (elapsed < relax ? relax - elapsed : std::max(p_.relax_max_time - elapsed, 0.0)) +
             p_.shear_duration;
      break;
    case Phase::shear:
      left = std::max(p_.shear_duration - elapsed, 0.0);
      break;
    case Phase::done:
      break;
  }
  return static_cast<std::uint64_t>(left / dt);
}

FaultProtocol::Snapshot FaultProtocol::snapshot() const {
  return {static_cast<int>(phase_),
          phase_start_,
          start_stress_,
          ke_peak_,
          ke_window_,
          window_step_,
          top_stress_,
          shear_start_,
          record_};
}

void FaultProtocol::restore(const Snapshot& s, bool shear_sum_counted) {
  phase_ = static_cast<Phase>(s.phase);
  phase_start_ = s.phase_start;
  start_stress_ = s.start_stress;
  ke_peak_ = s.ke_peak;
  ke_window_ = s.ke_window;
  window_step_ = s.window_step;
  top_stress_ = s.top_stress;
  shear_start_ = s.shear_start;
  record_ = s.record;
  skip_shear_sum_ = false;
  if (phase_ == Phase::done && std::isfinite(shear_start_)) {
    // phase_start_ is when the shear ended.
    const double sheared = phase_start_ - shear_start_;
    if (sheared < p_.shear_duration) {
      logger()->info(
          "protocol.shear_duration = {} s is longer than the {:.6g} s this run had sheared when it finished: "
          "the shear phase goes on",
          p_.shear_duration, sheared);
      phase_ = Phase::shear;
      phase_start_ = shear_start_;
      skip_shear_sum_ = shear_sum_counted;
    }
  }
}

}  // namespace gouge
