// Slip events from the macroscopic time series and the recurrence time between large slips
// (G18 section 4.3; PHYSICS.md sections 6.4 and 6.6).
//
// For each sample interval j (from record j-1 to record j):
//   friction drop           dmu_j = mu_{j-1} - mu_j          (1)
//   kinetic-energy release  dK_j  = E_k,j - E_k,j-1          (J)
//   thickness drop          dh_j  = h_{j-1} - h_j            (m)
// The interval is a slip if dmu_j > friction_drop_min (3e-5) and dK_j > kinetic_energy_release_min
// (3e-8 J). dh_j is kept even when it is <= 0.
//
// Recurrence (section 6.6, the project's rule):
//  1. slip intervals separated by at most `merge_gap` (g, default 1) unmarked intervals form one event;
//  2. its magnitudes are the sums of dmu, dK, dh over its slip intervals ("sum"), or the differences
//     between the value at the onset and the extreme value inside the event ("peak_to_trough":
//     mu_onset - min mu, max E_k - E_k,onset, h_onset - min h);
//  3. its time is the onset, the start of its first slip interval ("onset"), or the record of
//     largest E_k inside it ("peak_kinetic_energy");
//  4. it is large if its friction drop >= large_friction_drop_min (3e-4, "friction_drop"), or if its
//     kinetic-energy release is at least the median over all events ("top_half_kinetic_energy");
//  (with take_spread_drop, set for block-averaged series: the sample right after the last slip
//  sample belongs to the event too when the friction still falls there, dmu > friction_drop_min:
//  a block mean spreads a drop inside block c over the samples into blocks c and c+1, and the
//  second may show the kinetic energy already decaying; with "sum" it adds its dmu and dh, not its
//  dK, which is the decay after the burst);
//  5. the recurrence times are the differences between the times of consecutive large events, after
//     removing the first large event of the window (drop_first) and any event that may go on past the
//     end of the window (drop_cut: its last slip interval is within merge_gap intervals of the end).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "gouge/analysis/statistics.hpp"

namespace gouge::analysis {

enum class EventMagnitude { sum, peak_to_trough };
enum class EventTime { onset, peak_kinetic_energy };
enum class LargeEvent { friction_drop, top_half_kinetic_energy };
EventMagnitude event_magnitude_from_name(const std::string& name);
EventTime event_time_from_name(const std::string& name);
LargeEvent large_event_from_name(const std::string& name);
const char* event_magnitude_name(EventMagnitude m);
const char* event_time_name(EventTime t);
const char* large_event_name(LargeEvent l);

struct SlipParams {
  double friction_drop_min = 3e-5;           // 1
  double kinetic_energy_release_min = 3e-8;  // J
  std::int64_t merge_gap = 1;                // intervals
  EventMagnitude magnitude = EventMagnitude::sum;
  EventTime time = EventTime::onset;
  LargeEvent large = LargeEvent::friction_drop;
  double large_friction_drop_min = 3e-4;  // 1
  bool drop_first = true;
  bool drop_cut = true;
  bool take_spread_drop = false;  // set by the analysis for block means (analysis.interval > 0)
};

// The per-interval changes of the whole window (one value per interval, rows - 1).
struct IntervalChanges {
  std::vector<double> friction_drop;
  std::vector<double> kinetic_energy_release;
  std::vector<double> thickness_drop;
};
IntervalChanges interval_changes(std::span<const double> friction, std::span<const double> kinetic_energy,
                                 std::span<const double> thickness);

// The slip intervals (section 6.4).
struct Slips {
  std::vector<std::int64_t> interval;  // index j-1 of the interval (0 = the first of the window)
  std::vector<double> time;            // time of record j, the end of the interval (s)
  std::vector<double> friction_drop;
  std::vector<double> kinetic_energy_release;
  std::vector<double> thickness_drop;
};

// Merged events (section 6.6, steps 2-4).
struct SlipEvents {
  std::vector<std::int64_t> first_interval;  // first and last slip interval of the event
  std::vector<std::int64_t> last_interval;
  std::vector<std::int64_t> slip_intervals;  // number of slip intervals in it
  std::vector<double> onset_time;            // time of record first_interval (s)
  std::vector<double> end_time;              // time of record last_interval + 1 (+ 1 if spread) (s)
  std::vector<double> peak_time;             // time of the largest E_k in the event (s)
  std::vector<double> time;                  // onset_time or peak_time, as chosen (s)
  std::vector<double> friction_drop;
  std::vector<double> kinetic_energy_release;
  std::vector<double> thickness_drop;
  std::vector<std::uint8_t> large;
  std::vector<std::uint8_t> cut;     // may go on past the end of the window
  std::vector<std::uint8_t> spread;  // took in the sample after its last slip sample (take_spread_drop)
  std::size_t count() const { return onset_time.size(); }
};

struct SlipAnalysis {
  IntervalChanges changes;
  Slips slips;
  SlipEvents events;
  std::vector<double> recurrence_time;    // s
  double large_kinetic_energy_cut = nan;  // the median used by "top_half_kinetic_energy" (J)
};

// `time`, `friction`, `kinetic_energy`, `thickness`: the records of the analysed window, equal lengths.
SlipAnalysis analyse_slips(std::span<const double> time, std::span<const double> friction,
                           std::span<const double> kinetic_energy, std::span<const double> thickness,
                           const SlipParams& params);

}  // namespace gouge::analysis
