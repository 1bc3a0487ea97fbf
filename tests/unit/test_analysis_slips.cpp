// Tests of the slip events and the recurrence rule (PHYSICS.md sections 6.4, 6.6) on a synthetic
// sawtooth of friction, kinetic energy and thickness with a known number of slips, known drops and
// a known recurrence time.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "gouge/analysis/slip_events.hpp"
#include "gouge/core/error.hpp"

namespace {

using namespace gouge::analysis;

constexpr double dts = 2e-3;  // s between records
constexpr int period = 50;    // intervals per stick-slip cycle
constexpr int cycles = 10;
constexpr double rise = 1e-4;     // friction rise per stick interval
constexpr double drop = 0.01;     // friction drop per slip interval (two per cycle)
constexpr double k_base = 1e-6;   // J
constexpr double k_jump = 2e-6;   // J per slip interval
constexpr double dilate = 1e-7;   // m per stick interval
constexpr double compact = 2e-6;  // m per slip interval

// Each cycle of 50 intervals: 10 stick intervals, slip, pause (flat), slip, decay (kinetic energy back to the
// base), then 36 stick intervals, one of which (interval 30) is a micro-slip: a friction drop of 1e-4 with a
// kinetic-energy rise of only 1e-9 J (below the 3e-8 J threshold). The series ends with 20 more stick
// intervals, so no event is cut by the end.
struct Sawtooth {
  std::vector<double> time, mu, ek, h;
};

Sawtooth sawtooth() {
  Sawtooth s;
  double mu = 0.4, ek = k_base, h = 0.0117;
  auto record = [&] {
    s.time.push_back(static_cast<double>(s.time.size()) * dts);
    s.mu.push_back(mu);
    s.ek.push_back(ek);
    s.h.push_back(h);
  };
  auto stick = [&] {
    mu += rise;
    h += dilate;
    ek = k_base;
    record();
  };
  record();
  for (int c = 0; c < cycles; ++c) {
    for (int i = 0; i < 10; ++i) stick();
    mu -= drop, ek += k_jump, h -= compact, record();  // slip
    record();                                          // pause: nothing changes
    mu -= drop, ek += k_jump, h -= compact, record();  // slip
    ek = k_base, record();                             // decay of the kinetic energy
    for (int i = 0; i < 36; ++i) {
      if (i == 16) {
        mu -= rise, ek = k_base + 1e-9, record();  // micro-slip, filtered out by the kinetic energy
      } else {
        stick();
      }
    }
  }
  for (int i = 0; i < 20; ++i) stick();
  return s;
}

TEST(AnalysisSlips, SawtoothSlipsEventsAndRecurrence) {
  const Sawtooth s = sawtooth();
  ASSERT_EQ(s.time.size(), static_cast<std::size_t>(cycles * period + 20 + 1));
  const SlipAnalysis a = analyse_slips(s.time, s.mu, s.ek, s.h, SlipParams{});

  // Two slip intervals per cycle, each with the known drops.
  ASSERT_EQ(a.slips.time.size(), static_cast<std::size_t>(2 * cycles));
  for (std::size_t i = 0; i < a.slips.time.size(); ++i) {
    EXPECT_NEAR(a.slips.friction_drop[i], drop, 1e-12);
    EXPECT_NEAR(a.slips.kinetic_energy_release[i], k_jump, 1e-18);
    EXPECT_NEAR(a.slips.thickness_drop[i], compact, 1e-15);
  }
  EXPECT_EQ(a.slips.interval[0], 10);
  EXPECT_EQ(a.slips.interval[1], 12);

  // With g = 1 the two slips of a cycle (one flat interval apart) are one event; with g = 0 they are two.
  const SlipEvents& e = a.events;
  ASSERT_EQ(e.count(), static_cast<std::size_t>(cycles));
  for (std::size_t i = 0; i < e.count(); ++i) {
    EXPECT_EQ(e.slip_intervals[i], 2);
    EXPECT_NEAR(e.friction_drop[i], 2 * drop, 1e-12);
    EXPECT_NEAR(e.kinetic_energy_release[i], 2 * k_jump, 1e-18);
    EXPECT_NEAR(e.thickness_drop[i], 2 * compact, 1e-15);
    EXPECT_NEAR(e.onset_time[i], (static_cast<double>(i) * period + 10) * dts, 1e-12);
    EXPECT_NEAR(e.end_time[i], (static_cast<double>(i) * period + 13) * dts, 1e-12);
    EXPECT_EQ(e.large[i], 1);
    EXPECT_EQ(e.cut[i], 0);
  }
  // Recurrence: the first large event is dropped, 9 onsets remain, 8 recurrence times of 50 records.
  ASSERT_EQ(a.recurrence_time.size(), static_cast<std::size_t>(cycles - 2));
  for (double t : a.recurrence_time) EXPECT_NEAR(t, period * dts, 1e-12);
  std::printf(
      "sawtooth: %zu slips (expected %d), %zu events (expected %d), recurrence %.6g s (expected %.6g s) x "
      "%zu\n",
      a.slips.time.size(), 2 * cycles, e.count(), cycles, a.recurrence_time[0], period * dts,
      a.recurrence_time.size());

  SlipParams g0;
  g0.merge_gap = 0;
  const SlipAnalysis b = analyse_slips(s.time, s.mu, s.ek, s.h, g0);
  EXPECT_EQ(b.events.count(), static_cast<std::size_t>(2 * cycles));
  EXPECT_NEAR(b.events.friction_drop[0], drop, 1e-12);

  SlipParams keep_first;
  keep_first.drop_first = false;
  EXPECT_EQ(analyse_slips(s.time, s.mu, s.ek, s.h, keep_first).recurrence_time.size(),
            static_cast<std::size_t>(cycles - 1));
}

TEST(AnalysisSlips, PeakToTroughAndPeakTime) {
  const Sawtooth s = sawtooth();
  SlipParams p;
  p.magnitude = EventMagnitude::peak_to_trough;
  p.time = EventTime::peak_kinetic_energy;
  const SlipAnalysis a = analyse_slips(s.time, s.mu, s.ek, s.h, p);
  ASSERT_EQ(a.events.count(), static_cast<std::size_t>(cycles));
  // mu at the onset minus the lowest mu of the event (the flat pause does not change it), the largest
  // E_k (after the second slip) minus E_k at the onset, h at the onset minus the lowest h.
  EXPECT_NEAR(a.events.friction_drop[3], 2 * drop, 1e-12);
  EXPECT_NEAR(a.events.kinetic_energy_release[3], 2 * k_jump, 1e-18);
  EXPECT_NEAR(a.events.thickness_drop[3], 2 * compact, 1e-15);
  EXPECT_NEAR(a.events.peak_time[3], (3.0 * period + 13) * dts, 1e-12);
  for (double t : a.recurrence_time) EXPECT_NEAR(t, period * dts, 1e-12);
}

TEST(AnalysisSlips, ThresholdsAndLargeEvents) {
  const Sawtooth s = sawtooth();
  // A kinetic-energy threshold below 1e-9 J lets the micro-slips in: 3 slips per cycle.
  SlipParams low;
  low.kinetic_energy_release_min = 1e-10;
  const SlipAnalysis a = analyse_slips(s.time, s.mu, s.ek, s.h, low);
  EXPECT_EQ(a.slips.time.size(), static_cast<std::size_t>(3 * cycles));
  // The micro-slips are small events (friction drop 1e-4 < 3e-4): the recurrence is unchanged.
  EXPECT_EQ(a.events.count(), static_cast<std::size_t>(2 * cycles));
  ASSERT_EQ(a.recurrence_time.size(), static_cast<std::size_t>(cycles - 2));
  for (double t : a.recurrence_time) EXPECT_NEAR(t, period * dts, 1e-12);
  // Top half by kinetic-energy release: the median of 10 x 4e-6 J and 10 x 1e-9 J is their mean,
  // 2.0005e-6 J, so the large events are the ten real slips again.
  low.large = LargeEvent::top_half_kinetic_energy;
  const SlipAnalysis b = analyse_slips(s.time, s.mu, s.ek, s.h, low);
  EXPECT_NEAR(b.large_kinetic_energy_cut, 0.5 * (4e-6 + 1e-9), 1e-18);
  EXPECT_EQ(b.recurrence_time.size(), static_cast<std::size_t>(cycles - 2));
}

TEST(AnalysisSlips, EventCutByTheEndOfTheWindow) {
  Sawtooth s = sawtooth();
  // Stop the series in the middle of the last cycle's slip: that event may go on and is left out.
  const std::size_t keep = static_cast<std::size_t>((cycles - 1) * period + 12) + 1;
  s.time.resize(keep), s.mu.resize(keep), s.ek.resize(keep), s.h.resize(keep);
  const SlipAnalysis a = analyse_slips(s.time, s.mu, s.ek, s.h, SlipParams{});
  ASSERT_EQ(a.events.count(), static_cast<std::size_t>(cycles));
  EXPECT_EQ(a.events.cut.back(), 1);
  EXPECT_EQ(a.recurrence_time.size(), static_cast<std::size_t>(cycles - 3));
}

TEST(AnalysisSlips, Errors) {
  const std::vector<double> a = {1, 2, 3}, b = {1, 2};
  EXPECT_THROW(analyse_slips(a, a, b, a, SlipParams{}), gouge::Error);
  SlipParams p;
  p.merge_gap = -1;
  EXPECT_THROW(analyse_slips(a, a, a, a, p), gouge::Error);
  EXPECT_THROW(event_magnitude_from_name("max"), gouge::Error);
}

}  // namespace
