// Tests of the analysis statistics (quantiles, boxplot, CCDF, correlations, log-binned PDFs) and of
// the distribution fits (power law by maximum likelihood, log-normal), against values worked out by
// hand or from the defining formulas (scipy/numpy values quoted where they were used as the oracle).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "gouge/analysis/distribution_fit.hpp"
#include "gouge/analysis/statistics.hpp"
#include "gouge/core/rng.hpp"

namespace {

using namespace gouge::analysis;

TEST(AnalysisStatistics, QuantilesAreNumpyLinear) {
  const std::vector<double> v = {4.0, 1.0, 3.0, 2.0};
  // numpy.quantile([1, 2, 3, 4], [.25, .5, .75]) = [1.75, 2.5, 3.25]
  EXPECT_DOUBLE_EQ(quantile(v, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(quantile(v, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(quantile(v, 0.75), 3.25);
  EXPECT_DOUBLE_EQ(quantile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile(v, 1.0), 4.0);
  EXPECT_TRUE(std::isnan(quantile(std::vector<double>{}, 0.5)));
  EXPECT_DOUBLE_EQ(mean(v), 2.5);
}

TEST(AnalysisStatistics, BoxplotWhiskersAtOneAndAHalfIqr) {
  const std::vector<double> v = {1.0, 2.0, 3.0, 4.0, 100.0};
  const BoxplotStats b = boxplot(v);
  // Sorted 1 2 3 4 100: Q1 = 2, Q2 = 3, Q3 = 4, IQR = 2, whiskers at -1 and 7.
  EXPECT_EQ(b.count, 5u);
  EXPECT_DOUBLE_EQ(b.q1, 2.0);
  EXPECT_DOUBLE_EQ(b.median, 3.0);
  EXPECT_DOUBLE_EQ(b.q3, 4.0);
  EXPECT_DOUBLE_EQ(b.iqr, 2.0);
  EXPECT_DOUBLE_EQ(b.whisker_low, -1.0);
  EXPECT_DOUBLE_EQ(b.whisker_high, 7.0);
  EXPECT_DOUBLE_EQ(b.data_low, 1.0);
  EXPECT_DOUBLE_EQ(b.data_high, 4.0);
  EXPECT_EQ(b.outliers, 1u);
  EXPECT_DOUBLE_EQ(b.mean, 22.0);
  EXPECT_TRUE(std::isnan(boxplot(std::vector<double>{}).median));
}

TEST(AnalysisStatistics, CcdfIsFractionAtLeastEachValue) {
  const Ccdf c = ccdf(std::vector<double>{3.0, 1.0, 2.0, 2.0});
  ASSERT_EQ(c.value.size(), 4u);
  EXPECT_EQ(c.value, (std::vector<double>{1.0, 2.0, 2.0, 3.0}));
  EXPECT_EQ(c.probability, (std::vector<double>{1.0, 0.75, 0.5, 0.25}));
}

TEST(AnalysisStatistics, PearsonAndSpearman) {
  const std::vector<double> x = {1, 2, 3, 4, 5};
  // scipy.stats.pearsonr([1,2,3,4,5], [2,4,5,4,5]) = 0.7745966692414834 (= sqrt(0.6))
  EXPECT_NEAR(pearson(x, std::vector<double>{2, 4, 5, 4, 5}), std::sqrt(0.6), 1e-14);
  EXPECT_NEAR(pearson(x, std::vector<double>{3, 5, 7, 9, 11}), 1.0, 1e-15);
  EXPECT_NEAR(pearson(x, std::vector<double>{5, 4, 3, 2, 1}), -1.0, 1e-15);
  // Ties: ranks of [5,6,7,8,7] are [1,2,3.5,5,3.5]; scipy.stats.spearmanr gives 0.8207826816681233.
  EXPECT_EQ(average_ranks(std::vector<double>{5, 6, 7, 8, 7}), (std::vector<double>{1, 2, 3.5, 5, 3.5}));
  EXPECT_NEAR(spearman(x, std::vector<double>{5, 6, 7, 8, 7}), 0.8207826816681233, 1e-14);
  EXPECT_TRUE(std::isnan(pearson(x, std::vector<double>{1, 1, 1, 1, 1})));
  EXPECT_TRUE(std::isnan(pearson(std::vector<double>{1}, std::vector<double>{1})));
}

TEST(AnalysisStatistics, LogBinsAlignToDecades) {
  const std::vector<double> e = log_bin_edges(1.5e-6, 3e-4, 10);
  // log10(1.5e-6) = -5.82 -> first edge 10^-5.9; log10(3e-4) = -3.52 -> last edge 10^-3.5: 24 bins.
  ASSERT_EQ(e.size(), 25u);
  EXPECT_NEAR(e.front(), std::pow(10.0, -5.9), 1e-18);
  EXPECT_NEAR(e.back(), std::pow(10.0, -3.5), 1e-15);
  for (std::size_t k = 1; k < e.size(); ++k) EXPECT_NEAR(e[k] / e[k - 1], std::pow(10.0, 0.1), 1e-12);
  EXPECT_TRUE(log_bin_edges(0.0, 1.0, 10).empty());
  EXPECT_EQ(log_bin_edges(1.0, 1.0, 10).size(), 2u);
}

TEST(AnalysisStatistics, BinnedPdfIntegratesToTheFractionCounted) {
  const std::vector<double> edges = {1.0, 10.0, 100.0};
  const std::vector<double> v = {2.0, 3.0, 50.0, 100.0, 1000.0};
  const BinnedPdf p = binned_pdf(v, edges, 5.0);
  EXPECT_EQ(p.count, (std::vector<std::size_t>{2, 2}));  // 100 is in the last bin, 1000 outside
  EXPECT_DOUBLE_EQ(p.density[0], 2.0 / (5.0 * 9.0));
  EXPECT_DOUBLE_EQ(p.density[1], 2.0 / (5.0 * 90.0));
  EXPECT_DOUBLE_EQ(p.centres[0], std::sqrt(10.0));
}

// Pareto samples with p(x) ~ x^-alpha for x >= x_min, by inversion: x = x_min (1 - u)^(-1/(alpha-1)).
std::vector<double> pareto(double alpha, double x_min, std::size_t n, std::uint64_t seed) {
  gouge::Rng rng(seed);
  std::vector<double> v(n);
  for (double& x : v) x = x_min * std::pow(1.0 - rng.uniform(), -1.0 / (alpha - 1.0));
  return v;
}

TEST(AnalysisFit, PowerLawExponentOfAHandSample) {
  // x_min = 1, values 1, e, e^2: sum ln = 3, alpha = 1 + 3/3 = 2, standard error 1/sqrt(3).
  const std::vector<double> v = {1.0, std::exp(1.0), std::exp(2.0)};
  PowerLawOptions o;
  o.x_min = 1.0;
  const PowerLawFit f = fit_power_law(v, o);
  EXPECT_NEAR(f.exponent, 2.0, 1e-14);
  EXPECT_NEAR(f.standard_error, 1.0 / std::sqrt(3.0), 1e-14);
  EXPECT_EQ(f.n_tail, 3u);
}

TEST(AnalysisFit, PowerLawRecoversParetoExponent) {
  const double alpha = 1.5, x_min = 2e-6;
  const std::vector<double> v = pareto(alpha, x_min, 10000, 20180905);
  PowerLawOptions fixed;
  fixed.x_min = x_min;
  const PowerLawFit f = fit_power_law(v, fixed);
  std::printf("power law, x_min given: alpha = %.4f +- %.4f (expected %.2f, n = %zu)\n", f.exponent,
              f.standard_error, alpha, f.n_tail);
  EXPECT_NEAR(f.exponent, alpha, 0.05);
  EXPECT_NEAR(f.standard_error, (alpha - 1.0) / 100.0, 1e-3);
  const PowerLawFit a = fit_power_law(v);
  std::printf(
      "power law, x_min by KS: alpha = %.4f +- %.4f, x_min = %.4g (true %.4g), n_tail = %zu, D = %.4f\n",
      a.exponent, a.standard_error, a.x_min, x_min, a.n_tail, a.ks_distance);
  EXPECT_TRUE(a.x_min_automatic);
  EXPECT_NEAR(a.exponent, alpha, 0.05);
  EXPECT_GE(a.n_tail, 50u);
  EXPECT_LT(a.ks_distance, 0.05);
}

TEST(AnalysisFit, PowerLawCutOffDiscardsABody) {
  // Uniform body below 1e-5 (30 % of the values), Pareto tail above: the KS cut-off should find the tail.
  std::vector<double> v = pareto(1.5, 1e-5, 7000, 7);
  gouge::Rng rng(8);
  for (int i = 0; i < 3000; ++i) v.push_back(rng.uniform(1e-7, 1e-5));
  const PowerLawFit a = fit_power_law(v);
  std::printf("power law with a body: alpha = %.4f +- %.4f, x_min = %.4g (tail starts at 1e-5)\n", a.exponent,
              a.standard_error, a.x_min);
  EXPECT_NEAR(a.exponent, 1.5, 0.05);
  EXPECT_GT(a.x_min, 0.5e-5);
}

TEST(AnalysisFit, LogNormalRecoversParameters) {
  const double mu = std::log(2e-5), sigma = 0.8;
  gouge::Rng rng(42);
  std::vector<double> v;
  for (int i = 0; i < 5000; ++i) {  // Box-Muller: two normal deviates per pair of uniforms
    const double r = std::sqrt(-2.0 * std::log(1.0 - rng.uniform()));
    const double t = 2.0 * M_PI * rng.uniform();
    v.push_back(std::exp(mu + sigma * r * std::cos(t)));
    v.push_back(std::exp(mu + sigma * r * std::sin(t)));
  }
  const LogNormalFit f = fit_log_normal(v);
  std::printf("log-normal: mu = %.4f (expected %.4f), sigma = %.4f (expected %.4f), median %.4g m\n", f.mu,
              mu, f.sigma, sigma, f.median);
  EXPECT_NEAR(f.mu / mu, 1.0, 0.05);
  EXPECT_NEAR(f.sigma / sigma, 1.0, 0.05);
  EXPECT_NEAR(f.median / std::exp(mu), 1.0, 0.05);
  EXPECT_EQ(f.n, 10000u);
}

}  // namespace
