// The samples the slip rule works on (PHYSICS.md section 6.4; docs/analysis.md "Sample interval
// of the slip rule"): the recorded friction, kinetic energy and thickness themselves (interval 0,
// the paper's rule applied to every record), or those series taken at a longer interval T = n x the
// record interval Dt_s, for runs that record far more often in time than the paper's 2 ms:
//
//   "mean"   (default)  block averages: sample k is the mean of records k n .. k n + n - 1 of the
//                       window, at the mean time of those records. This is a moving average of
//                       length T followed by decimation: its gain for a sine of frequency f is
//                       |sin(pi f T) / (pi f T)| (zero at f = 1/T, 2/T, ...), so vibration faster
//                       than 1/T is suppressed rather than folded into the band of the slips;
//   "sample"            decimation: sample k is record k n (an instantaneous value every T, as the
//                       paper's records are). Vibration faster than the Nyquist rate 1/(2T) is
//                       aliased with its full amplitude.
//
// Records after the last whole block are left out ("mean"); the count is returned.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace gouge::analysis {

enum class SamplingMethod { mean, sample };
SamplingMethod sampling_method_from_name(const std::string& name);  // "mean", "sample"
const char* sampling_method_name(SamplingMethod m);

// The number of records per slip sample for `interval` (s; 0: every record) and the run's record
// interval (s). Fails, naming analysis.interval, its value and what is allowed, if interval is
// negative or not finite, shorter than the record interval, or not a whole multiple of it (within
// a relative 1e-6, so that 2e-3 with records every 5e-5 s is 40).
std::size_t records_per_sample(double interval, double record_interval);

// Means of consecutive blocks of n values (the trailing values that do not fill a block are left out).
std::vector<double> block_means(std::span<const double> values, std::size_t n);
// Every n-th value, starting with the first.
std::vector<double> decimate(std::span<const double> values, std::size_t n);

// The series the slip rule uses.
struct SlipSeries {
  SamplingMethod method = SamplingMethod::mean;
  std::size_t records_per_sample = 1;  // n
  double sample_interval = 0.0;        // n x the record interval (s)
  std::size_t records_left_out = 0;    // trailing records of the window in no sample
  std::vector<double> time;            // s: mean time of the block ("mean") or time of the record
  std::vector<double> friction;        // (1)
  std::vector<double> kinetic_energy;  // J
  std::vector<double> thickness;       // m
  std::size_t size() const { return time.size(); }
};

// `time`, `friction`, `kinetic_energy`, `thickness`: the records of the window (equal lengths).
// n = 1 returns them unchanged (both methods). Fails if fewer than 2 samples result.
SlipSeries slip_series(std::span<const double> time, std::span<const double> friction,
                       std::span<const double> kinetic_energy, std::span<const double> thickness,
                       std::size_t n, double record_interval, SamplingMethod method);

}  // namespace gouge::analysis
