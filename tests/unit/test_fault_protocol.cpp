// The fault protocol's progress estimate (FaultProtocol::estimated_steps, remaining_steps),
// against hand-computed phase lengths.
#include <gtest/gtest.h>

#include "gouge/protocol/fault_protocol.hpp"

namespace {

gouge::ProtocolParams params() {
  gouge::ProtocolParams p;
  p.consolidation_velocity = 0.2;  // m/s: 1 mm closes in 5 ms
  p.load_ramp_time = 0.004;        // s
  p.relax_max_time = 0.02;         // s: the estimate assumes half, 10 ms
  p.shear_duration = 0.1;          // s
  return p;
}

constexpr double dt = 1e-6;        // s
constexpr double closing = 1e-3;   // m
constexpr double tolerance = 1.0;  // steps: the estimate truncates to whole steps

// A protocol in `phase` since `start` (s).
gouge::FaultProtocol in_phase(gouge::Phase phase, double start) {
  gouge::FaultProtocol f(params(), 0.1, 1e-3);
  gouge::FaultProtocol::Snapshot s = f.snapshot();
  s.phase = static_cast<int>(phase);
  s.phase_start = start;
  f.restore(s);
  return f;
}

}  // namespace

TEST(FaultProtocolEstimate, WholeRunIsTheSumOfThePhaseShares) {
  const gouge::FaultProtocol f(params(), 0.1, 1e-3);
  // 5 ms + 4 ms + 10 ms + 100 ms = 0.119 s = 119,000 steps.
  EXPECT_NEAR(static_cast<double>(f.estimated_steps(dt, closing)), 119000.0, tolerance);
  EXPECT_NEAR(static_cast<double>(f.remaining_steps(0.0, dt, closing)), 119000.0, tolerance);
}

TEST(FaultProtocolEstimate, ConsolidationPastItsShareCountsOnlyTheLaterPhases) {
  // 2 ms into consolidation: 3 ms of it left + 114 ms.
  EXPECT_NEAR(
      static_cast<double>(in_phase(gouge::Phase::consolidate, 0.0).remaining_steps(0.002, dt, closing)),
      117000.0, tolerance);
  // 8 ms into a consolidation planned at 5 ms (it ends on the stress): only the 114 ms after it.
  EXPECT_NEAR(
      static_cast<double>(in_phase(gouge::Phase::consolidate, 0.0).remaining_steps(0.008, dt, closing)),
      114000.0, tolerance);
}

TEST(FaultProtocolEstimate, LoadRelaxAndShear) {
  // Load ramp started at 6 ms, now 7 ms: 3 ms + 10 ms + 100 ms.
  EXPECT_NEAR(static_cast<double>(in_phase(gouge::Phase::load, 0.006).remaining_steps(0.007, dt, closing)),
              113000.0, tolerance);
  // Relaxation 4 ms in: 6 ms of its half share + 100 ms.
  EXPECT_NEAR(static_cast<double>(in_phase(gouge::Phase::relax, 0.01).remaining_steps(0.014, dt, closing)),
              106000.0, tolerance);
  // Relaxation 15 ms in, past its half share: up to its 20 ms limit, 5 ms + 100 ms.
  EXPECT_NEAR(static_cast<double>(in_phase(gouge::Phase::relax, 0.01).remaining_steps(0.025, dt, closing)),
              105000.0, tolerance);
  // Shear 30 ms in: 70 ms.
  EXPECT_NEAR(static_cast<double>(in_phase(gouge::Phase::shear, 0.03).remaining_steps(0.06, dt, closing)),
              70000.0, tolerance);
  EXPECT_EQ(in_phase(gouge::Phase::done, 0.03).remaining_steps(0.2, dt, closing), 0u);
}
