#include "gouge/analysis/slip_events.hpp"

#include <algorithm>

#include "gouge/core/error.hpp"

namespace gouge::analysis {

EventMagnitude event_magnitude_from_name(const std::string& name) {
  if (name == "sum") return EventMagnitude::sum;
  if (name == "peak_to_trough") return EventMagnitude::peak_to_trough;
  fail("unknown event magnitude '{}': expected \"sum\" or \"peak_to_trough\"", name);
}
EventTime event_time_from_name(const std::string& name) {
  if (name == "onset") return EventTime::onset;
  if (name == "peak_kinetic_energy") return EventTime::peak_kinetic_energy;
  fail("unknown event time '{}': expected \"onset\" or \"peak_kinetic_energy\"", name);
}
LargeEvent large_event_from_name(const std::string& name) {
  if (name == "friction_drop") return LargeEvent::friction_drop;
  if (name == "top_half_kinetic_energy") return LargeEvent::top_half_kinetic_energy;
  fail("unknown large-event rule '{}': expected \"friction_drop\" or \"top_half_kinetic_energy\"", name);
}
const char* event_magnitude_name(EventMagnitude m) {
  return m == EventMagnitude::sum ? "sum" : "peak_to_trough";
}
const char* event_time_name(EventTime t) {
  return t == EventTime::onset ? "onset" : "peak_kinetic_energy";
}
const char* large_event_name(LargeEvent l) {
  return l == LargeEvent::friction_drop ? "friction_drop" : "top_half_kinetic_energy";
}

IntervalChanges interval_changes(std::span<const double> friction, std::span<const double> kinetic_energy,
                                 std::span<const double> thickness) {
  const std::size_t rows = friction.size();
  if (kinetic_energy.size() != rows || thickness.size() != rows) {
    fail("slip events: friction, kinetic energy and thickness have {}, {} and {} records", rows,
         kinetic_energy.size(), thickness.size());
  }
  IntervalChanges c;
  for (std::size_t j = 1; j < rows; ++j) {
    c.friction_drop.push_back(friction[j - 1] - friction[j]);
    c.kinetic_energy_release.push_back(kinetic_energy[j] - kinetic_energy[j - 1]);
    c.thickness_drop.push_back(thickness[j - 1] - thickness[j]);
  }
  return c;
}

SlipAnalysis analyse_slips(std::span<const double> time, std::span<const double> friction,
                           std::span<const double> kinetic_energy, std::span<const double> thickness,
                           const SlipParams& p) {
  if (time.size() != friction.size()) {
    fail("slip events: {} times for {} friction records", time.size(), friction.size());
  }
  if (p.merge_gap < 0) fail("slip events: merge_gap must be >= 0 (got {})", p.merge_gap);
  SlipAnalysis a;
  a.changes = interval_changes(friction, kinetic_energy, thickness);
  const IntervalChanges& c = a.changes;
  const auto intervals = static_cast<std::int64_t>(c.friction_drop.size());

  // Slip intervals.
  std::vector<std::int64_t> marked;
  for (std::int64_t k = 0; k < intervals; ++k) {
    const auto u = static_cast<std::size_t>(k);
    if (c.friction_drop[u] > p.friction_drop_min &&
        c.kinetic_energy_release[u] > p.kinetic_energy_release_min) {
      marked.push_back(k);
      a.slips.interval.push_back(k);
      a.slips.time.push_back(time[u + 1]);
      a.slips.friction_drop.push_back(c.friction_drop[u]);
      a.slips.kinetic_energy_release.push_back(c.kinetic_energy_release[u]);
      a.slips.thickness_drop.push_back(c.thickness_drop[u]);
    }
  }

  // Merge: a new event starts when more than merge_gap unmarked intervals separate two slips.
  SlipEvents& e = a.events;
  for (std::size_t m = 0; m < marked.size();) {
    std::size_t last = m;
    while (last + 1 < marked.size() && marked[last + 1] - marked[last] - 1 <= p.merge_gap) ++last;
    const std::int64_t k0 = marked[m];
    const std::int64_t k1 = marked[last];
    // The sample after the last slip sample, taken in when the friction still falls there.
    const bool spread = p.take_spread_drop && k1 + 1 < intervals &&
                        c.friction_drop[static_cast<std::size_t>(k1 + 1)] > p.friction_drop_min;
    const std::int64_t k_end = spread ? k1 + 1 : k1;
    const auto r0 = static_cast<std::size_t>(k0);         // record at the onset
    const auto r1 = static_cast<std::size_t>(k_end) + 1;  // record at the end
    double dmu = 0.0, dk = 0.0, dh = 0.0;
    if (p.magnitude == EventMagnitude::sum) {
      for (std::size_t q = m; q <= last; ++q) {
        const auto u = static_cast<std::size_t>(marked[q]);
        dmu += c.friction_drop[u];
        dk += c.kinetic_energy_release[u];
        dh += c.thickness_drop[u];
      }
      // The spread sample adds the rest of the drops; its kinetic-energy change (at most the
      // threshold: the energy rose in the block before) is the decay after the burst, not release.
      if (spread) {
        const auto u = static_cast<std::size_t>(k_end);
        dmu += c.friction_drop[u];
        dh += c.thickness_drop[u];
      }
    } else {
      double mu_min = friction[r0], k_max = kinetic_energy[r0], h_min = thickness[r0];
      for (std::size_t r = r0; r <= r1; ++r) {
        mu_min = std::min(mu_min, friction[r]);
        k_max = std::max(k_max, kinetic_energy[r]);
        h_min = std::min(h_min, thickness[r]);
      }
      dmu = friction[r0] - mu_min;
      dk = k_max - kinetic_energy[r0];
      dh = thickness[r0] - h_min;
    }
    std::size_t peak = r0;
    for (std::size_t r = r0; r <= r1; ++r) {
      if (kinetic_energy[r] > kinetic_energy[peak]) peak = r;
    }
    e.first_interval.push_back(k0);
    e.last_interval.push_back(k1);
    e.slip_intervals.push_back(static_cast<std::int64_t>(last - m + 1));
    e.onset_time.push_back(time[r0]);
    e.end_time.push_back(time[r1]);
    e.peak_time.push_back(time[peak]);
    e.time.push_back(p.time == EventTime::onset ? time[r0] : time[peak]);
    e.friction_drop.push_back(dmu);
    e.kinetic_energy_release.push_back(dk);
    e.thickness_drop.push_back(dh);
    e.spread.push_back(spread ? 1 : 0);
    e.cut.push_back(k_end + p.merge_gap >= intervals - 1 ? 1 : 0);
    m = last + 1;
  }

  // Large events.
  if (p.large == LargeEvent::top_half_kinetic_energy) {
    a.large_kinetic_energy_cut = quantile(e.kinetic_energy_release, 0.5);
  }
  for (std::size_t i = 0; i < e.count(); ++i) {
    const bool large = p.large == LargeEvent::friction_drop
                           ? e.friction_drop[i] >= p.large_friction_drop_min
                           : e.kinetic_energy_release[i] >= a.large_kinetic_energy_cut;
    e.large.push_back(large ? 1 : 0);
  }

  // Recurrence times.
  std::vector<double> times;
  bool first = true;
  for (std::size_t i = 0; i < e.count(); ++i) {
    if (!e.large[i]) continue;
    if (first && p.drop_first) {
      first = false;
      continue;
    }
    first = false;
    if (p.drop_cut && e.cut[i]) continue;
    times.push_back(e.time[i]);
  }
  for (std::size_t i = 1; i < times.size(); ++i) a.recurrence_time.push_back(times[i] - times[i - 1]);
  return a;
}

}  // namespace gouge::analysis
