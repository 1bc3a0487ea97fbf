// A runnable simulation: a prepared Model, its time step and length, and the hooks the run driver
// calls (set-up, per-step controls, extra recorded quantities, a closing check against the
// analytic answer). Verification cases and, later, the fault-gouge model implement it. Built from
// plain parameter structs; io/case_config reads those from the configuration.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "gouge/core/blob.hpp"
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
  // Case-specific lines for `gouge info` (e.g. the model beside the paper's counts).
  virtual std::vector<std::string> info_lines() const { return {}; }

  Model model;
  double dt = 0.0;  // s
  // Steps between evaluations of the 6-node composite elements' forces, which are held in between
  // (Stepper::set_composite_every; 1: every step). The runner sets it on the Stepper before any
  // restore.
  int composite_every = 1;
  std::uint64_t total_steps = 0;
  std::uint64_t record_every = 1;

  // Steps between snapshots and checkpoints (0: none); set by the case's configuration.
  std::uint64_t snapshot_every = 0;
  std::uint64_t checkpoint_every = 0;

  // Called once before the first step (damping, initial velocities, force contributors), and
  // again after a resume, once the restart state has been restored.
  virtual void start(Stepper& /*stepper*/, State& /*state*/) {}
  // True when the run is complete. Default: after total_steps steps (total_steps is then also the
  // progress estimate).
  virtual bool finished(const State& state) const { return state.step >= total_steps; }
  // Estimated steps left (progress line); default: up to total_steps.
  virtual std::uint64_t remaining_steps(const State& state) const {
    return total_steps > state.step ? total_steps - state.step : 0;
  }
  // Scalars stored as attributes of every file the run writes (e.g. normal_load).
  virtual std::vector<std::pair<std::string, double>> file_attributes() const { return {}; }
  // Names of the phases; the phase dataset stores the index of phase(state) in this list.
  virtual std::vector<std::string> phase_names() const { return {"run"}; }
  // The case's own restart state (protocol phase, contact history, ...), exactly.
  virtual void save(Blob& /*blob*/) const {}
  virtual void restore(const Blob& /*blob*/) {}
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
