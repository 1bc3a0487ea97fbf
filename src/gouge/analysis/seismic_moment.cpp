#include "gouge/analysis/seismic_moment.hpp"

#include <cmath>

#include "gouge/core/error.hpp"

namespace gouge::analysis {

Coherence coherence_from_name(const std::string& name) {
  if (name == "spacing") return Coherence::spacing;
  if (name == "literal") return Coherence::literal;
  fail("unknown coherence definition '{}': expected \"spacing\" or \"literal\"", name);
}

const char* coherence_name(Coherence c) {
  return c == Coherence::spacing ? "spacing" : "literal";
}

MomentSeries seismic_moments(std::span<const double> x, std::size_t rows, std::size_t sensors,
                             const MomentParams& p) {
  if (x.size() != rows * sensors) {
    fail("seismic moment: {} sensor positions given for {} rows of {} sensors", x.size(), rows, sensors);
  }
  if (p.coherence == Coherence::spacing && !(p.sensor_spacing > 0.0)) {
    fail("seismic moment: the sensor spacing must be > 0 for the \"spacing\" coherence (got {} m)",
         p.sensor_spacing);
  }
  MomentSeries m;
  m.reference.assign(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(rows > 0 ? sensors : 0));
  const std::size_t samples = rows > 1 ? rows - 1 : 0;
  m.moment.assign(samples, 0.0);
  m.active.assign(samples, 0);
  m.centroid.assign(samples, nan);
  m.gyration.assign(samples, nan);
  m.coherence.assign(samples, nan);
  m.mean_slip.assign(samples, nan);
  m.event_class.assign(samples, MomentClass::none);
  const double delta = p.noise_threshold;
  std::vector<double> s(sensors);
  for (std::size_t j = 1; j < rows; ++j) {
    double sum = 0.0, first = 0.0;
    std::int64_t n = 0;
    for (std::size_t i = 0; i < sensors; ++i) {
      const double dx = p.drive_direction * (x[j * sensors + i] - x[(j - 1) * sensors + i]);
      s[i] = dx - delta >= 0.0 ? dx : 0.0;
      if (s[i] - delta >= 0.0) ++n;
      sum += s[i];
      first += s[i] * m.reference[i];
    }
    const std::size_t k = j - 1;
    m.moment[k] = sum;
    m.active[k] = n;
    if (n == 0 || !(sum > 0.0)) continue;
    const double centre = first / sum;
    double second = 0.0;
    for (std::size_t i = 0; i < sensors; ++i) {
      const double d = centre - m.reference[i];
      second += s[i] * d * d;
    }
    const double r = std::sqrt(second / sum);
    const double nn = static_cast<double>(n);
    m.centroid[k] = centre;
    m.gyration[k] = r;
    m.coherence[k] = p.coherence == Coherence::spacing ? std::sqrt(12.0) * r / (nn * p.sensor_spacing)
                                                       : (r * 1e3) / (std::sqrt(12.0) * nn);
    m.mean_slip[k] = sum / nn;
    const bool coherent = m.coherence[k] < p.coherence_max && m.mean_slip[k] > p.coherent_min_mean_slip;
    m.event_class[k] = coherent ? MomentClass::coherent : MomentClass::non_coherent;
  }
  return m;
}

}  // namespace gouge::analysis
