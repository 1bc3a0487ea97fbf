// Progress reporting for long runs: on a terminal a single self-overwriting line (phase, simulated
// time, steps/s, ETA); otherwise a plain log line every `log_interval` seconds of wall time.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace gouge {

class Progress {
 public:
  Progress(std::uint64_t total_steps, double dt, double log_interval_s = 10.0);
  // Call every step or so; cheap when no report is due. remaining(): estimated steps left, called
  // only when a report is due (the total is then step + remaining).
  template <class Remaining>
  void update(std::uint64_t step, double time, const std::string& phase, Remaining remaining) {
    if (due(step)) report(step, time, phase, remaining());
  }
  // Ends the terminal line and logs the totals.
  void finish(std::uint64_t step, double time);
  double elapsed_s() const;

 private:
  using Clock = std::chrono::steady_clock;
  bool due(std::uint64_t step);
  void report(std::uint64_t step, double time, const std::string& phase, std::uint64_t remaining);
  std::uint64_t total_;
  double dt_;
  double log_interval_;
  bool tty_;
  Clock::time_point start_, last_;
  std::uint64_t last_step_ = 0;
  std::uint64_t first_step_ = 0;
  bool started_ = false;
  double rate_ = 0.0;
};

}  // namespace gouge
