#include "progress.hpp"

#include <unistd.h>

#include <fmt/format.h>
#include <cmath>
#include <cstdio>

#include "gouge/core/log.hpp"

namespace gouge {

Progress::Progress(std::uint64_t total_steps, double dt, double log_interval_s)
    : total_(total_steps), dt_(dt), log_interval_(log_interval_s), tty_(isatty(STDERR_FILENO) != 0) {
  start_ = last_ = Clock::now();
}

double Progress::elapsed_s() const {
  return std::chrono::duration<double>(Clock::now() - start_).count();
}

bool Progress::due(std::uint64_t step) {
  if (!started_) {
    started_ = true;
    first_step_ = last_step_ = step;
    start_ = last_ = Clock::now();
    return false;
  }
  if ((step & 63) != 0) return false;
  const double since = std::chrono::duration<double>(Clock::now() - last_).count();
  return since >= (tty_ ? 0.5 : log_interval_);
}

void Progress::report(std::uint64_t step, double time, const std::string& phase, std::uint64_t remaining) {
  const auto now = Clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  const double inst = static_cast<double>(step - last_step_) / since;
  rate_ = rate_ > 0.0 ? 0.7 * rate_ + 0.3 * inst : inst;
  last_ = now;
  last_step_ = step;
  total_ = step + remaining;
  const double eta = static_cast<double>(remaining) / rate_;
  const double pct = total_ > 0 ? 100.0 * static_cast<double>(step) / static_cast<double>(total_) : 100.0;
  const std::string line = fmt::format("[{}] t = {:.6g} s  step {}/{} ({:.1f}%)  {:.3g} steps/s  ETA {}",
                                       phase, time, step, total_, pct, rate_, format_duration(eta));
  if (tty_) {
    std::fprintf(stderr, "\r%-100s", line.c_str());
    std::fflush(stderr);
  } else {
    logger()->info("{}", line);
  }
}

void Progress::finish(std::uint64_t step, double time) {
  if (tty_) std::fprintf(stderr, "\n");
  const double el = elapsed_s();
  logger()->info("finished: {} steps, t = {:.6g} s simulated in {} ({:.3g} steps/s)", step - first_step_,
                 time, format_duration(el), el > 0.0 ? static_cast<double>(step - first_step_) / el : 0.0);
  (void)dt_;
}

}  // namespace gouge
