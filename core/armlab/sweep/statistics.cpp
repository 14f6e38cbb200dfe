#include "armlab/sweep/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <tbb/parallel_for.h>

#include "armlab/sweep/sweep_spec.hpp"

namespace armlab::sweep {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double mean(const std::vector<double>& values) {
  double sum = 0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}
}  // namespace

double quantileOfSorted(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return kNaN;
  const double h = static_cast<double>(sorted.size() - 1) * p;
  const auto below = static_cast<std::size_t>(std::floor(h));
  if (below + 1 >= sorted.size()) return sorted.back();
  return sorted[below] + (h - static_cast<double>(below)) * (sorted[below + 1] - sorted[below]);
}

Interval bootstrapMeanInterval(const std::vector<double>& values, int resamples, std::uint64_t seed, double level) {
  if (values.empty() || resamples < 1) return {kNaN, kNaN};
  const std::size_t n = values.size();
  std::vector<double> means(static_cast<std::size_t>(resamples));
  // Each resample reads only its own counter stream: the result does not depend on how TBB splits the range.
  tbb::parallel_for(0, resamples, [&](int b) {
    const UniformStream stream(seed, static_cast<std::uint64_t>(b));  // = unitUniform(seed, b, k), hashed once
    double sum = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const auto index = static_cast<std::size_t>(stream.at(k) * static_cast<double>(n));
      sum += values[std::min(index, n - 1)];
    }
    means[static_cast<std::size_t>(b)] = sum / static_cast<double>(n);
  });
  std::sort(means.begin(), means.end());
  const double tail = (1.0 - level) / 2.0;
  return {quantileOfSorted(means, tail), quantileOfSorted(means, 1.0 - tail)};
}

WilcoxonResult wilcoxonSignedRank(const std::vector<double>& differences) {
  WilcoxonResult result;
  std::vector<double> d;
  for (double x : differences)
    if (x != 0.0 && std::isfinite(x)) d.push_back(x);
  const std::size_t n = d.size();
  result.nonZero = n;
  if (n == 0) return result;
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return std::fabs(d[a]) < std::fabs(d[b]); });
  double tieTerm = 0;
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j + 1 < n && std::fabs(d[order[j + 1]]) == std::fabs(d[order[i]])) ++j;
    const double averageRank = 0.5 * static_cast<double>(i + j) + 1.0;  // ranks i+1 … j+1
    for (std::size_t k = i; k <= j; ++k) (d[order[k]] > 0 ? result.rankSumPositive : result.rankSumNegative) += averageRank;
    const double t = static_cast<double>(j - i + 1);
    tieTerm += t * t * t - t;
    i = j + 1;
  }
  const double nn = static_cast<double>(n);
  const double expected = nn * (nn + 1) / 4.0;
  const double variance = nn * (nn + 1) * (2 * nn + 1) / 24.0 - tieTerm / 48.0;
  if (variance <= 0) return result;
  result.z = (result.rankSumPositive - expected) / std::sqrt(variance);
  result.pValue = std::erfc(std::fabs(result.z) / std::sqrt(2.0));
  return result;
}

SampleSummary summarize(const std::vector<double>& values, int resamples, std::uint64_t seed) {
  SampleSummary s;
  std::vector<double> finite;
  finite.reserve(values.size());
  for (double v : values)
    if (std::isfinite(v)) finite.push_back(v);
  s.count = finite.size();
  if (finite.empty()) {
    s.mean = s.median = s.minimum = s.maximum = s.q05 = s.q25 = s.q75 = s.q95 = kNaN;
    s.meanInterval = {kNaN, kNaN};
    return s;
  }
  s.mean = mean(finite);
  s.meanInterval = bootstrapMeanInterval(finite, resamples, seed);
  std::sort(finite.begin(), finite.end());
  s.minimum = finite.front();
  s.maximum = finite.back();
  s.median = quantileOfSorted(finite, 0.5);
  s.q05 = quantileOfSorted(finite, 0.05);
  s.q25 = quantileOfSorted(finite, 0.25);
  s.q75 = quantileOfSorted(finite, 0.75);
  s.q95 = quantileOfSorted(finite, 0.95);
  return s;
}

}  // namespace armlab::sweep
