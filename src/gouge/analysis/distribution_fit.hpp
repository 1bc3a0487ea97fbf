// Maximum-likelihood fits of the seismic-moment distributions (PHYSICS.md section 6.2, G18 Fig. 7):
// a continuous power law p(x) ~ x^-alpha above a lower cut-off x_min, and a log-normal.
//
// Power law (Clauset, Shalizi & Newman 2009, SIAM Review 51:661, eqs 3.1, 3.2, 3.9):
//   alpha = 1 + n / sum_i ln(x_i / x_min)   over the n values x_i >= x_min,
//   standard error (alpha - 1) / sqrt(n),
//   with x_min either given or chosen to minimise the Kolmogorov-Smirnov distance
//   D = max_x |S(x) - P(x)| between the empirical CDF S of the tail and the fitted CDF
//   P(x) = 1 - (x / x_min)^(1 - alpha).
// Log-normal: mu and sigma of ln x by maximum likelihood (mean, and standard deviation with
// divisor n); the density is p(x) = exp(-(ln x - mu)^2 / (2 sigma^2)) / (x sigma sqrt(2 pi)).
#pragma once

#include <cstddef>
#include <span>

#include "gouge/analysis/statistics.hpp"

namespace gouge::analysis {

struct PowerLawFit {
  double exponent = nan;        // alpha in p(x) ~ x^-alpha
  double standard_error = nan;  // (alpha - 1)/sqrt(n_tail)
  double x_min = nan;           // lower cut-off used (same unit as the values)
  std::size_t n_tail = 0;       // values >= x_min
  std::size_t n_total = 0;      // positive values offered
  double ks_distance = nan;     // D of the fit
  bool x_min_automatic = false;
};

struct PowerLawOptions {
  double x_min = 0.0;                 // > 0: use this cut-off; 0: choose it by minimum KS distance
  std::size_t min_tail = 50;          // an automatic x_min keeps at least this many values above it
  std::size_t max_candidates = 1000;  // automatic x_min: at most this many candidates (spread by rank)
};

// Non-positive and non-finite values are ignored. Fewer than 2 values in the tail (or min_tail for
// an automatic cut-off) give NaN parameters.
PowerLawFit fit_power_law(std::span<const double> values, const PowerLawOptions& options = {});

struct LogNormalFit {
  double mu = nan;      // mean of ln x (x in the unit of the values)
  double sigma = nan;   // standard deviation of ln x (divisor n)
  double median = nan;  // exp(mu)
  std::size_t n = 0;
};

// Non-positive and non-finite values are ignored; fewer than 2 values give NaN.
LogNormalFit fit_log_normal(std::span<const double> values);

}  // namespace gouge::analysis
