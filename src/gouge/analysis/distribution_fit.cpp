#include "gouge/analysis/distribution_fit.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace gouge::analysis {

namespace {

std::vector<double> positive_sorted(std::span<const double> values) {
  std::vector<double> v;
  v.reserve(values.size());
  for (double x : values) {
    if (x > 0.0 && std::isfinite(x)) v.push_back(x);
  }
  std::sort(v.begin(), v.end());
  return v;
}

struct TailFit {
  double alpha = nan;
  double ks = nan;
};

// MLE exponent and KS distance of the tail v[first..] (sorted ascending) above x_min = v[first]
// or the given x_min (<= v[first]).
TailFit fit_tail(const std::vector<double>& v, std::size_t first, double x_min) {
  const std::size_t n = v.size() - first;
  TailFit f;
  if (n < 2) return f;
  double log_sum = 0.0;
  for (std::size_t i = first; i < v.size(); ++i) log_sum += std::log(v[i] / x_min);
  if (!(log_sum > 0.0)) return f;
  f.alpha = 1.0 + static_cast<double>(n) / log_sum;
  double d = 0.0;
  for (std::size_t i = first; i < v.size(); ++i) {
    const double model = 1.0 - std::pow(v[i] / x_min, 1.0 - f.alpha);
    const double k = static_cast<double>(i - first);
    // The empirical CDF jumps at v[i] from k/n to (k+1)/n.
    d = std::max({d, std::abs(model - k / static_cast<double>(n)),
                  std::abs(model - (k + 1.0) / static_cast<double>(n))});
  }
  f.ks = d;
  return f;
}

}  // namespace

PowerLawFit fit_power_law(std::span<const double> values, const PowerLawOptions& options) {
  const std::vector<double> v = positive_sorted(values);
  PowerLawFit fit;
  fit.n_total = v.size();
  if (options.x_min > 0.0) {
    const auto first =
        static_cast<std::size_t>(std::lower_bound(v.begin(), v.end(), options.x_min) - v.begin());
    const TailFit t = fit_tail(v, first, options.x_min);
    fit.x_min = options.x_min;
    fit.n_tail = v.size() - first;
    fit.exponent = t.alpha;
    fit.ks_distance = t.ks;
  } else {
    fit.x_min_automatic = true;
    const std::size_t min_tail = std::max<std::size_t>(options.min_tail, 2);
    if (v.size() < min_tail) return fit;
    // Candidates: the distinct values that leave at least min_tail values at or above them.
    std::vector<std::size_t> candidates;
    for (std::size_t i = 0; i + min_tail <= v.size(); ++i) {
      if (i == 0 || v[i] != v[i - 1]) candidates.push_back(i);
    }
    const std::size_t max_c = std::max<std::size_t>(options.max_candidates, 1);
    if (candidates.size() > max_c) {
      std::vector<std::size_t> thinned;
      for (std::size_t k = 0; k < max_c; ++k) {
        thinned.push_back(candidates[k * (candidates.size() - 1) / std::max<std::size_t>(max_c - 1, 1)]);
      }
      thinned.erase(std::unique(thinned.begin(), thinned.end()), thinned.end());
      candidates = std::move(thinned);
    }
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t first : candidates) {
      const TailFit t = fit_tail(v, first, v[first]);
      if (std::isfinite(t.ks) && t.ks < best) {
        best = t.ks;
        fit.x_min = v[first];
        fit.n_tail = v.size() - first;
        fit.exponent = t.alpha;
        fit.ks_distance = t.ks;
      }
    }
  }
  if (fit.n_tail >= 2 && std::isfinite(fit.exponent)) {
    fit.standard_error = (fit.exponent - 1.0) / std::sqrt(static_cast<double>(fit.n_tail));
  }
  return fit;
}

LogNormalFit fit_log_normal(std::span<const double> values) {
  const std::vector<double> v = positive_sorted(values);
  LogNormalFit fit;
  fit.n = v.size();
  if (v.size() < 2) return fit;
  double s = 0.0;
  for (double x : v) s += std::log(x);
  fit.mu = s / static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (std::log(x) - fit.mu) * (std::log(x) - fit.mu);
  fit.sigma = std::sqrt(ss / static_cast<double>(v.size()));
  fit.median = std::exp(fit.mu);
  return fit;
}

}  // namespace gouge::analysis
