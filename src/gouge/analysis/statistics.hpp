// Descriptive statistics used by the analysis (PHYSICS.md sections 6.3, 6.5, 6.7): quantiles and
// boxplot statistics, the empirical complementary cumulative distribution function, Pearson and
// Spearman correlation, and probability densities on logarithmic bins.
//
// Every function is pure: values in, numbers out, no I/O. Empty or degenerate inputs give NaN (or
// empty arrays), never an exception, so that a run without events still produces a full summary.
#pragma once

#include <cstddef>
#include <limits>
#include <span>
#include <vector>

namespace gouge::analysis {

inline constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// Arithmetic mean; NaN for no values.
double mean(std::span<const double> values);

// The q-quantile (0 <= q <= 1) by linear interpolation between order statistics, the "type 7"
// definition of Hyndman & Fan (1996) and the default of numpy.quantile and R: with the values
// sorted, y_(0) <= ... <= y_(n-1), h = (n - 1) q and quantile = y_(floor h) + (h - floor h)
// (y_(floor h + 1) - y_(floor h)). NaN for no values.
double quantile(std::span<const double> values, double q);

// Boxplot statistics as G18 defines them (section 4.2): quartiles Q1, Q2 (median), Q3, the
// interquartile range IQR = Q3 - Q1, and the whiskers at Q1 - 1.5 IQR and Q3 + 1.5 IQR. Also the
// most extreme values inside the whiskers (where matplotlib draws its whisker ends) and the number of
// values outside them.
struct BoxplotStats {
  std::size_t count = 0;
  double q1 = nan, median = nan, q3 = nan, iqr = nan;
  double whisker_low = nan, whisker_high = nan;  // Q1 - 1.5 IQR, Q3 + 1.5 IQR
  double data_low = nan, data_high = nan;        // smallest value >= whisker_low, largest <= whisker_high
  std::size_t outliers = 0;                      // values outside [whisker_low, whisker_high]
  double min = nan, max = nan, mean = nan;
};
BoxplotStats boxplot(std::span<const double> values);

// The empirical CCDF (G18 eq. 15, PHYSICS.md section 6.5): with the n values sorted ascending,
// y_(1) <= ... <= y_(n), CCDF(y_(k)) = (n - k + 1)/n, the fraction of values >= y_(k) (ties are
// listed one by one, each with its own k).
struct Ccdf {
  std::vector<double> value;        // sorted ascending
  std::vector<double> probability;  // (n - k + 1)/n, from 1 down to 1/n
};
Ccdf ccdf(std::span<const double> values);

// Pearson's product-moment correlation of paired values; NaN for fewer than 2 pairs or a constant
// input.
double pearson(std::span<const double> x, std::span<const double> y);
// Ranks 1..n with ties given the mean of the ranks they span (as scipy.stats.rankdata "average").
std::vector<double> average_ranks(std::span<const double> values);
// Spearman's rank correlation: Pearson's r of the average ranks (scipy.stats.spearmanr).
double spearman(std::span<const double> x, std::span<const double> y);

// Logarithmically spaced bin edges aligned to decades: from 10^(floor(log10(lo) b)/b) to
// 10^(ceil(log10(hi) b)/b) with b bins per decade. At least one bin; empty if lo or hi is not a
// positive finite number or hi < lo.
std::vector<double> log_bin_edges(double lo, double hi, int bins_per_decade);

// A histogram turned into a probability density: density_k = count_k / (normaliser * width_k).
// Values outside [edges.front(), edges.back()] are not counted; the last bin includes its upper edge.
struct BinnedPdf {
  std::vector<double> edges;    // bins + 1
  std::vector<double> centres;  // geometric centres sqrt(e_k e_k+1), bins
  std::vector<std::size_t> count;
  std::vector<double> density;
};
BinnedPdf binned_pdf(std::span<const double> values, const std::vector<double>& edges, double normaliser);

}  // namespace gouge::analysis
