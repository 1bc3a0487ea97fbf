#include "gouge/analysis/slip_sampling.hpp"

#include <cmath>

#include "gouge/core/error.hpp"

namespace gouge::analysis {

SamplingMethod sampling_method_from_name(const std::string& name) {
  if (name == "mean") return SamplingMethod::mean;
  if (name == "sample") return SamplingMethod::sample;
  fail("analysis.interval_method = \"{}\": expected \"mean\" (block averages) or \"sample\" (decimation)",
       name);
}

const char* sampling_method_name(SamplingMethod m) {
  return m == SamplingMethod::mean ? "mean" : "sample";
}

std::size_t records_per_sample(double interval, double record_interval) {
  if (!std::isfinite(record_interval) || record_interval <= 0.0) {
    fail("analysis.interval: the run's record interval (dt x record_every) is {} s; it must be > 0",
         record_interval);
  }
  if (!std::isfinite(interval) || interval < 0.0) {
    fail(
        "analysis.interval = {} s: must be 0 (every record) or a whole multiple k >= 1 of the record "
        "interval {} s",
        interval, record_interval);
  }
  if (interval == 0.0) return 1;
  const double ratio = interval / record_interval;
  const double k = std::round(ratio);
  if (ratio < 1.0 - 1e-6) {
    fail(
        "analysis.interval = {} s is shorter than the record interval {} s: allowed are 0 (every "
        "record) or k x {} s, k = 1, 2, ...",
        interval, record_interval, record_interval);
  }
  if (std::abs(ratio - k) > 1e-6 * k) {
    fail(
        "analysis.interval = {} s is not a whole multiple of the record interval {} s ({:.6g} records): "
        "allowed are 0 (every record) or k x {} s, k = 1, 2, ... (nearest: {} s)",
        interval, record_interval, ratio, record_interval, k * record_interval);
  }
  return static_cast<std::size_t>(k);
}

std::vector<double> block_means(std::span<const double> values, std::size_t n) {
  if (n == 0) fail("block_means: the block length must be >= 1");
  std::vector<double> out;
  for (std::size_t b = 0; (b + 1) * n <= values.size(); ++b) {
    double s = 0.0;
    for (std::size_t i = b * n; i < (b + 1) * n; ++i) s += values[i];
    out.push_back(s / static_cast<double>(n));
  }
  return out;
}

std::vector<double> decimate(std::span<const double> values, std::size_t n) {
  if (n == 0) fail("decimate: the step must be >= 1");
  std::vector<double> out;
  for (std::size_t i = 0; i < values.size(); i += n) out.push_back(values[i]);
  return out;
}

SlipSeries slip_series(std::span<const double> time, std::span<const double> friction,
                       std::span<const double> kinetic_energy, std::span<const double> thickness,
                       std::size_t n, double record_interval, SamplingMethod method) {
  const std::size_t rows = time.size();
  if (friction.size() != rows || kinetic_energy.size() != rows || thickness.size() != rows) {
    fail("slip series: time, friction, kinetic energy and thickness have {}, {}, {} and {} records", rows,
         friction.size(), kinetic_energy.size(), thickness.size());
  }
  if (n == 0) fail("slip series: records per sample must be >= 1");
  SlipSeries s;
  s.method = method;
  s.records_per_sample = n;
  s.sample_interval = static_cast<double>(n) * record_interval;
  if (n == 1) {
    s.time.assign(time.begin(), time.end());
    s.friction.assign(friction.begin(), friction.end());
    s.kinetic_energy.assign(kinetic_energy.begin(), kinetic_energy.end());
    s.thickness.assign(thickness.begin(), thickness.end());
  } else if (method == SamplingMethod::mean) {
    s.time = block_means(time, n);
    s.friction = block_means(friction, n);
    s.kinetic_energy = block_means(kinetic_energy, n);
    s.thickness = block_means(thickness, n);
    s.records_left_out = rows - s.time.size() * n;
  } else {
    s.time = decimate(time, n);
    s.friction = decimate(friction, n);
    s.kinetic_energy = decimate(kinetic_energy, n);
    s.thickness = decimate(thickness, n);
    s.records_left_out = rows == 0 ? 0 : rows - 1 - (s.time.size() - 1) * n;
  }
  if (s.size() < 2) {
    fail(
        "analysis.interval = {} s ({} records per sample, method \"{}\"): the window's {} records ({} s) "
        "give {} sample(s); the slip rule needs at least 2 (shorten the interval or start the window "
        "earlier)",
        s.sample_interval, n, sampling_method_name(method), rows, static_cast<double>(rows) * record_interval,
        s.size());
  }
  return s;
}

}  // namespace gouge::analysis
