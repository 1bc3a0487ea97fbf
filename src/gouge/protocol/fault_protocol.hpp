// The loading protocol of the fault-gouge model (G18 section 3; issue 4), run automatically:
//   1. consolidate  the bars approach each other at `consolidation_velocity` (each moves at half of
//                   it, reached by a linear ramp over `consolidation_ramp_time`) until the normal
//                   stress on the top bar reaches `consolidation_stress`; keep rho c v of the
//                   plates (the dynamic stress of a moving face) well below it;
//   2. load         the top bar is held; the force on the bottom bar (free in y, fixed in x) is
//                   ramped from the consolidation stress to the normal load P over `load_ramp_time`;
//   3. relax        dynamic relaxation with mass-proportional damping `relax_damping` until the
//                   kinetic energy has levelled off (PHYSICS.md 1.3): it is below
//                   `relax_fraction` of its peak and changed over the last `relax_window` steps
//                   by less than `relax_tolerance` of that level; or until `relax_max_time`;
//   4. shear        the top bar moves at V in x only, the bottom bar in y only under P, for
//                   `shear_duration` (s) of shear.
// Each phase is logged with the condition that ended it. Stresses are forces over
// (bar length x thickness).
#pragma once

#include <cstdint>
#include <limits>
#include <string>

#include "gouge/solver/stepper.hpp"

namespace gouge {

struct ProtocolParams {
  double consolidation_velocity = 0.02;   // m/s, closing speed of the two bars together
  double consolidation_ramp_time = 1e-3;  // s, the bars accelerate to it linearly (no shock wave)
  double consolidation_stress = 0.0;      // Pa; 0: the normal load
  double consolidation_damping = 0.0;     // 1/s, mass damping during consolidation and loading
  double normal_load = 12e3;              // Pa, P
  double load_ramp_time = 0.01;           // s
  double relax_damping = 500.0;           // 1/s
  double relax_tolerance = 1e-3;          // relative change of kinetic energy over the window
  double relax_fraction = 1e-3;           // of the peak kinetic energy
  std::uint64_t relax_window = 1000;      // steps
  double relax_max_time = 0.2;            // s
  double shear_velocity = 0.5e-3;         // m/s, V
  double shear_damping = 0.0;             // 1/s, mass damping while shearing
  double shear_duration = 1.0;            // s of shear
  double max_consolidation_time = 1.0;    // s; consolidation that has not reached its stress by then fails
  // Multi-rate plates (time.composite_every, Stepper::set_composite_every): k, set on the stepper in
  // every phase, or from the start of shear only (time.composite_from = "shear"; every step before).
  // k is FaultGougeParams::composite_every, copied in by the fault-gouge case.
  int composite_every = 1;
  bool composite_from_shear = false;
};

enum class Phase : int { consolidate = 0, load = 1, relax = 2, shear = 3, done = 4 };
const char* phase_name(Phase p);
inline constexpr const char* phase_names_csv = "consolidate,load,relax,shear,done";

class FaultProtocol {
 public:
  // bar_length: length of the loading bars (m); thickness (m).
  FaultProtocol(const ProtocolParams& p, double bar_length, double thickness);

  // Sets the controls of the current phase at simulated time `time` (call once before the first
  // step and after a resume, with the state's time: a consolidation resumed after its velocity ramp
  // goes on at full speed).
  void apply(Stepper& stepper, double time) const;
  // Called before every step: checks the phase's stopping rule and moves on when it holds.
  void before_step(Stepper& stepper, const State& state);
  Phase phase() const { return phase_; }
  bool finished() const { return phase_ == Phase::done; }
  // Time since the shear phase began (s); 0 before it.
  double shear_time(const State& state) const;
  // Simulated time at which the shear phase began (s); NaN before it.
  double shear_start_time() const { return shear_start_; }
  // Normal stress on the top bar (Pa) measured at the last check.
  double top_stress() const { return top_stress_; }
  double phase_start_time() const { return phase_start_; }
  // Rough number of steps the whole protocol takes (for progress estimates): the consolidation
  // distance at the consolidation velocity, the load ramp, half the relaxation limit, the shear.
  std::uint64_t estimated_steps(double dt, double consolidation_distance) const;
  // Rough number of steps left at `time` (s): what the current phase has left of its share in
  // estimated_steps (a phase that ends on a condition and has run past its share: nothing, or for
  // the relaxation what is left of relax_max_time) and the shares of the phases after it.
  std::uint64_t remaining_steps(double time, double dt, double consolidation_distance) const;

  // What each phase ended with (for the run's closing checks).
  struct Record {
    double consolidation_stress = 0.0;  // top-bar normal stress when consolidation ended (Pa)
    double relaxed_load = 0.0;          // plate's push on the bottom bar when relaxation ended (N)
    double shear_load_sum = 0.0;        // sum over shear steps of that push (N)
    double shear_applied_sum = 0.0;     // sum over shear steps of the applied force (N)
    std::uint64_t shear_steps = 0;
  };
  const Record& record() const { return record_; }
  const ProtocolParams& params() const { return p_; }

  // Protocol state for checkpoints.
  struct Snapshot {
    int phase = 0;
    double phase_start = 0.0;
    double start_stress = 0.0;
    double ke_peak = 0.0;
    double ke_window = -1.0;
    std::uint64_t window_step = 0;
    double top_stress = 0.0;
    double shear_start = std::numeric_limits<double>::quiet_NaN();  // NaN before shear
    Record record;
  };
  Snapshot snapshot() const;
  // Restores a snapshot. A run that had finished its shear (phase done) but whose
  // protocol.shear_duration is now longer than the shear it did goes on shearing: a finished run
  // extended by `gouge run --resume DIR --set protocol.shear_duration=T` continues as the same run
  // with duration T would have. `shear_sum_counted`: the snapshot's Record already holds the sums of
  // the step at which it finished (checkpoints written before the shear start was saved).
  void restore(const Snapshot& s, bool shear_sum_counted = false);

 private:
  void enter(Phase next, Stepper& stepper, const State& state, const std::string& reason);
  double applied_force(double time) const;
  void set_consolidation_speed(Stepper& stepper, double elapsed) const;

  ProtocolParams p_;
  double length_, thickness_;
  Phase phase_ = Phase::consolidate;
  double phase_start_ = 0.0;
  double start_stress_ = 0.0;  // stress at the end of consolidation
  double ke_peak_ = 0.0;
  double ke_window_ = -1.0;
  std::uint64_t window_step_ = 0;
  double top_stress_ = 0.0;
  double shear_start_ = std::numeric_limits<double>::quiet_NaN();
  bool skip_shear_sum_ = false;  // the next shear step's load is in record_ already (restore)
  Record record_;
};

}  // namespace gouge
