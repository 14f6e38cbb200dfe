#pragma once
// Statistics of a sweep's rows (issue 12): quantiles, percentile-bootstrap intervals of the mean with a fixed seed,
// and the Wilcoxon signed-rank test of paired differences. docs/sweeps.md states each definition.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace armlab::sweep {

/// Quantile p ∈ [0, 1] of sorted values by linear interpolation between order statistics (Hyndman–Fan type 7,
/// numpy's and R's default): h = (n − 1) p, x[⌊h⌋] + (h − ⌊h⌋)(x[⌊h⌋+1] − x[⌊h⌋]). NaN for an empty sample.
double quantileOfSorted(const std::vector<double>& sorted, double p);

struct Interval {
  double low = 0, high = 0;
};

/// Percentile bootstrap interval of the mean at `level`: `resamples` resamples of n values drawn with replacement,
/// index k of resample b = ⌊n · u(seed, b, k)⌋ with the counter-based generator of the draws, so the interval is
/// the same for any thread count. NaN bounds for an empty sample.
Interval bootstrapMeanInterval(const std::vector<double>& values, int resamples, std::uint64_t seed,
                               double level = 0.95);

struct WilcoxonResult {
  std::size_t nonZero = 0;  ///< pairs left after dropping zero differences
  double rankSumPositive = 0;  ///< W+ = sum of the ranks of |d| over d > 0 (average ranks for ties)
  double rankSumNegative = 0;  ///< W−
  double z = 0;                ///< (W+ − n(n+1)/4) / σ
  double pValue = 1;           ///< two-sided, 2 Φ(−|z|)
};
/// Wilcoxon signed-rank test of differences d (paired a − b), normal approximation: zero differences dropped
/// (Wilcoxon's method), σ² = n(n+1)(2n+1)/24 − Σ(t³ − t)/48 over groups of t tied |d|, no continuity correction
/// (scipy.stats.wilcoxon(d, zero_method="wilcox", correction=False, method="approx")). p = 1 when n = 0.
WilcoxonResult wilcoxonSignedRank(const std::vector<double>& differences);

struct SampleSummary {
  std::size_t count = 0;
  double mean = 0, median = 0, minimum = 0, maximum = 0;
  double q05 = 0, q25 = 0, q75 = 0, q95 = 0;
  Interval meanInterval;  ///< bootstrap 95 %
};
/// Summary of the finite values (NaN and ±inf are left out; count says how many remained).
SampleSummary summarize(const std::vector<double>& values, int resamples, std::uint64_t seed);

}  // namespace armlab::sweep
