#include "gouge/analysis/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace gouge::analysis {

namespace {

std::vector<double> sorted_copy(std::span<const double> values) {
  std::vector<double> v(values.begin(), values.end());
  std::sort(v.begin(), v.end());
  return v;
}

// Type-7 quantile of already sorted values.
double sorted_quantile(const std::vector<double>& v, double q) {
  if (v.empty()) return nan;
  const double h = static_cast<double>(v.size() - 1) * std::clamp(q, 0.0, 1.0);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace

double mean(std::span<const double> values) {
  if (values.empty()) return nan;
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

double quantile(std::span<const double> values, double q) {
  return sorted_quantile(sorted_copy(values), q);
}

BoxplotStats boxplot(std::span<const double> values) {
  BoxplotStats b;
  b.count = values.size();
  if (values.empty()) return b;
  const std::vector<double> v = sorted_copy(values);
  b.q1 = sorted_quantile(v, 0.25);
  b.median = sorted_quantile(v, 0.5);
  b.q3 = sorted_quantile(v, 0.75);
  b.iqr = b.q3 - b.q1;
  b.whisker_low = b.q1 - 1.5 * b.iqr;
  b.whisker_high = b.q3 + 1.5 * b.iqr;
  b.min = v.front();
  b.max = v.back();
  b.mean = mean(v);
  b.data_low = b.max;
  b.data_high = b.min;
  for (double x : v) {
    if (x < b.whisker_low || x > b.whisker_high) {
      ++b.outliers;
    } else {
      b.data_low = std::min(b.data_low, x);
      b.data_high = std::max(b.data_high, x);
    }
  }
  return b;
}

Ccdf ccdf(std::span<const double> values) {
  Ccdf c;
  c.value = sorted_copy(values);
  const std::size_t n = c.value.size();
  c.probability.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    c.probability[k] = static_cast<double>(n - k) / static_cast<double>(n);
  }
  return c;
}

double pearson(std::span<const double> x, std::span<const double> y) {
  const std::size_t n = std::min(x.size(), y.size());
  if (n < 2) return nan;
  const double mx = mean(x.first(n));
  const double my = mean(y.first(n));
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = x[i] - mx;
    const double dy = y[i] - my;
    sxy += dx * dy;
    sxx += dx * dx;
    syy += dy * dy;
  }
  if (sxx <= 0.0 || syy <= 0.0) return nan;
  return std::clamp(sxy / std::sqrt(sxx * syy), -1.0, 1.0);
}

std::vector<double> average_ranks(std::span<const double> values) {
  const std::size_t n = values.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  std::vector<double> rank(n);
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i + 1;
    while (j < n && values[order[j]] == values[order[i]]) ++j;
    const double r = 0.5 * static_cast<double>(i + 1 + j);  // mean of ranks i+1 .. j
    for (std::size_t k = i; k < j; ++k) rank[order[k]] = r;
    i = j;
  }
  return rank;
}

double spearman(std::span<const double> x, std::span<const double> y) {
  const std::size_t n = std::min(x.size(), y.size());
  const std::vector<double> rx = average_ranks(x.first(n));
  const std::vector<double> ry = average_ranks(y.first(n));
  return pearson(rx, ry);
}

std::vector<double> log_bin_edges(double lo, double hi, int bins_per_decade) {
  if (!(lo > 0.0) || !(hi >= lo) || !std::isfinite(hi) || bins_per_decade < 1) return {};
  const double b = bins_per_decade;
  // A small tolerance keeps a value sitting on a decade boundary from opening an empty bin.
  const double eps = 1e-9;
  const double k_lo = std::floor(std::log10(lo) * b + eps);
  double k_hi = std::ceil(std::log10(hi) * b - eps);
  if (k_hi <= k_lo) k_hi = k_lo + 1.0;
  std::vector<double> edges;
  for (double k = k_lo; k <= k_hi + 0.5; k += 1.0) edges.push_back(std::pow(10.0, k / b));
  // Keep every value inside despite rounding of pow().
  edges.front() = std::min(edges.front(), lo);
  edges.back() = std::max(edges.back(), hi);
  return edges;
}

BinnedPdf binned_pdf(std::span<const double> values, const std::vector<double>& edges, double normaliser) {
  BinnedPdf p;
  p.edges = edges;
  if (edges.size() < 2) return p;
  const std::size_t bins = edges.size() - 1;
  p.centres.resize(bins);
  p.count.assign(bins, 0);
  p.density.assign(bins, 0.0);
  for (std::size_t k = 0; k < bins; ++k) p.centres[k] = std::sqrt(edges[k] * edges[k + 1]);
  for (double x : values) {
    if (!(x >= edges.front() && x <= edges.back())) continue;
    auto it = std::upper_bound(edges.begin(), edges.end(), x);
    std::size_t k = static_cast<std::size_t>(it - edges.begin());
    k = (k == 0) ? 0 : std::min(k - 1, bins - 1);
    ++p.count[k];
  }
  for (std::size_t k = 0; k < bins; ++k) {
    const double width = edges[k + 1] - edges[k];
    p.density[k] = normaliser > 0.0 ? static_cast<double>(p.count[k]) / (normaliser * width) : nan;
  }
  return p;
}

}  // namespace gouge::analysis
