// A runnable simulation: a prepared Model, its time step and length, and the hooks the run driver
// calls (set-up, per-step controls, extra recorded quantities, a closing check against the
// analytic answer). Verification cases and, later, the fault-gouge model implement it. Built from
// plain parameter structs; io/case_config reads those from the configuration.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "gouge/solver/model.hpp"
#include "gouge/solver/state.hpp"
#include "gouge/solver/stepper.hpp"

namespace gouge {

// A recorded quantity besides the standard energies: a scalar (width 0) or a row of `width` values.
struct SeriesSpec {
  std::string name;
  std::string unit;
  std::string description;
  int width = 0;
};

// One line of a case's closing report: a measured value beside the expected one.
struct CheckResult {
  std::string quantity;
  std::string unit;
  double measured = 0.0;
  double expected = 0.0;
  double tolerance = 0.0;  // relative; 0 means report only
  bool passed() const;
};

class Case {
 public:
  virtual ~Case() = default;
  virtual std::string name() const = 0;
  // One-line description for logs and `gouge info`.
  virtual std::string description() const = 0;

  Model model;
  double dt = 0.0;  // s
  std::uint64_t total_steps = 0;
  std::uint64_t record_every = 1;

  // Called once before the first step (damping, initial velocities).
  virtual void start(Stepper& /*stepper*/, State& /*state*/) {}
  // Called before every step (time-dependent boundary conditions).
  virtual void before_step(Stepper& /*stepper*/, const State& /*state*/) {}
  // Name of the current phase for the progress line and the phase dataset.
  virtual std::string phase(const State& /*state*/) const { return "run"; }
  // Extra recorded quantities and their values at a record step (values.size() == series.size();
  // each entry has max(1, width) numbers).
  virtual std::vector<SeriesSpec> extra_series() const { return {}; }
  virtual void record_extra(const State& /*state*/, const Stepper& /*stepper*/,
                            std::vector<std::vector<double>>& /*values*/) {}
  // Called after the last step: compares what was measured with the analytic answer.
  virtual std::vector<CheckResult> finish(const State& /*state*/) { return {}; }
};

}  // namespace gouge
