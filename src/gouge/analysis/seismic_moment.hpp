// Seismic moment of every sample interval from the x positions of one row of sensors
// (G18 eqs 7-13, PHYSICS.md section 6.2; Geller et al. 2015).
//
// For sensor i and sample j (the interval from record j-1 to record j), with dx = d (x_i^j - x_i^{j-1})
// the motion along the drive direction d = sign(V):
//   s_i^j = dx if dx >= delta, else 0                          (eqs 7-8: backward and small motions are 0)
//   N^j   = number of sensors with s_i^j >= delta               (eq 9)
//   M^j   = sum_i s_i^j                                         (eq 10, a length: m)
//   X^j   = sum_i s_i^j x_i^0 / M^j                             (eq 11, m)
//   R^j   = sqrt(sum_i s_i^j (X^j - x_i^0)^2 / M^j)             (eq 12, m)
//   C^j   = sqrt(12) R^j / (N^j Delta)     (coherence "spacing", the project's reading, section 6.2)
//   C^j   = R^j[mm] / (sqrt(12) N^j)       (coherence "literal", eq 13 as printed, R in mm as in G18)
// x_i^0 are the positions at the start of the analysed window, Delta the sensor spacing, and
// delta = 1.8 V Dt_s the noise threshold. A sample with N^j >= 1 is an event; it is coherent (C)
// if C^j < C_max (2) and M^j/N^j > m_min (0.003 mm = 3e-6 m), non-coherent (NC) otherwise.
// For N sensors of spacing Delta moving alike, R = Delta sqrt((N^2 - 1)/12), so the "spacing"
// coherence of a compact event is sqrt(1 - 1/N^2) < 1.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "gouge/analysis/statistics.hpp"

namespace gouge::analysis {

enum class Coherence { spacing, literal };
Coherence coherence_from_name(const std::string& name);  // "spacing" or "literal"
const char* coherence_name(Coherence c);

// Event class of a sample.
enum class MomentClass : std::int64_t { none = 0, non_coherent = 1, coherent = 2 };

struct MomentParams {
  double noise_threshold = 1.8e-6;  // delta (m)
  double drive_direction = 1.0;     // +1 or -1: the sign of the shear velocity
  double sensor_spacing = 0.0;      // Delta (m), > 0 for the "spacing" coherence
  Coherence coherence = Coherence::spacing;
  double coherence_max = 2.0;            // C events have C < coherence_max
  double coherent_min_mean_slip = 3e-6;  // C events have M/N > this (m)
};

// One value per sample interval j = 1 .. rows-1 (index j-1).
struct MomentSeries {
  std::vector<double> moment;        // M (m)
  std::vector<std::int64_t> active;  // N
  std::vector<double> centroid;      // X (m), NaN where N = 0
  std::vector<double> gyration;      // R (m), NaN where N = 0
  std::vector<double> coherence;     // C (1), NaN where N = 0
  std::vector<double> mean_slip;     // M/N (m), NaN where N = 0
  std::vector<MomentClass> event_class;
  std::vector<double> reference;  // x_i^0 (m), the positions of the first row
};

// `x` holds `rows` records of `sensors` positions, row-major (record j, sensor i at j*sensors + i).
MomentSeries seismic_moments(std::span<const double> x, std::size_t rows, std::size_t sensors,
                             const MomentParams& params);

}  // namespace gouge::analysis
