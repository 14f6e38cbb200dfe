// Sweep statistics against independent references: numpy's default quantiles, scipy's Wilcoxon test, and the
// exact bootstrap distribution of the mean enumerated over every resample of a small sample.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <tbb/task_arena.h>

#include "armlab/sweep/statistics.hpp"
#include "armlab/sweep/sweep_spec.hpp"

namespace {

using namespace armlab::sweep;

TEST(SweepStatistics, QuantilesMatchNumpyDefault) {
  // numpy.quantile([3, 1, 4, 1, 5, 9, 2, 6], p) (linear method): 1.0, 1.75, 3.5, 5.25, 7.95 (7.949999999999998).
  std::vector<double> x = {3, 1, 4, 1, 5, 9, 2, 6};
  std::sort(x.begin(), x.end());
  EXPECT_DOUBLE_EQ(quantileOfSorted(x, 0.05), 1.0);
  EXPECT_DOUBLE_EQ(quantileOfSorted(x, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(quantileOfSorted(x, 0.5), 3.5);
  EXPECT_DOUBLE_EQ(quantileOfSorted(x, 0.75), 5.25);
  EXPECT_NEAR(quantileOfSorted(x, 0.95), 7.95, 1e-12);
  EXPECT_TRUE(std::isnan(quantileOfSorted({}, 0.5)));
}

TEST(SweepStatistics, WilcoxonMatchesScipyWithTiesAndZero) {
  // A sample with a zero difference and two groups of tied |d| (0.5 twice, 2 three times).
  // By hand: zero dropped, n = 9; ranks of |d| = 4, 1.5, 6, 6, 8, 9, 6, 3, 1.5 → W+ = 29.5, W− = 15.5;
  // σ² = 9·10·19/24 − ((2³ − 2) + (3³ − 3))/48 = 70.625; z = (29.5 − 22.5)/√70.625.
  // Independent reference: scipy 1.10 scipy.stats.wilcoxon(d, zero_method="wilcox", correction=False,
  // method="approx") gives statistic 15.5 (= min(W+, W−)) and p = 0.40487306185858307.
  const std::vector<double> d = {1.5, -0.5, 2.0, 2.0, -3.0, 0.0, 4.0, -2.0, 1.0, 0.5};
  const WilcoxonResult w = wilcoxonSignedRank(d);
  EXPECT_EQ(w.nonZero, 9u);
  EXPECT_DOUBLE_EQ(w.rankSumPositive, 29.5);
  EXPECT_DOUBLE_EQ(w.rankSumNegative, 15.5);
  EXPECT_NEAR(w.z, 7.0 / std::sqrt(70.625), 1e-14);
  EXPECT_NEAR(w.pValue, 0.40487306185858307, 1e-13);
}

TEST(SweepStatistics, WilcoxonAllZeroOrEmptyIsNoEvidence) {
  EXPECT_EQ(wilcoxonSignedRank({0.0, 0.0}).pValue, 1.0);
  EXPECT_EQ(wilcoxonSignedRank({}).nonZero, 0u);
}

TEST(SweepStatistics, BootstrapIntervalMatchesExactBootstrapDistribution) {
  // The exact bootstrap distribution of the mean of n = 5 values: all 5^5 = 3125 equally likely resamples.
  const std::vector<double> x = {1, 2, 4, 7, 11};
  std::vector<double> means;
  for (int a = 0; a < 5; ++a)
    for (int b = 0; b < 5; ++b)
      for (int c = 0; c < 5; ++c)
        for (int d = 0; d < 5; ++d)
          for (int e = 0; e < 5; ++e) means.push_back((x[a] + x[b] + x[c] + x[d] + x[e]) / 5.0);
  std::sort(means.begin(), means.end());
  const double exactLow = quantileOfSorted(means, 0.025), exactHigh = quantileOfSorted(means, 0.975);
  // 20,000 resamples with the fixed seed: the Monte-Carlo error of a 2.5 % quantile is about
  // √(p(1−p)/B)/f ≈ 0.03 here (bootstrap sd of the mean 1.62), so 0.1 is three of those.
  const Interval interval = bootstrapMeanInterval(x, 20000, 12345);
  EXPECT_NEAR(interval.low, exactLow, 0.1) << "exact " << exactLow;
  EXPECT_NEAR(interval.high, exactHigh, 0.1) << "exact " << exactHigh;
  EXPECT_LT(interval.low, 5.0);
  EXPECT_GT(interval.high, 5.0);
}

TEST(SweepStatistics, BootstrapIsTheSameForAnyThreadCount) {
  std::vector<double> x;
  for (int i = 0; i < 300; ++i) x.push_back(std::sin(0.37 * i) + 0.01 * i);
  Interval one, two;
  tbb::task_arena(1).execute([&] { one = bootstrapMeanInterval(x, 500, 99); });
  tbb::task_arena(2).execute([&] { two = bootstrapMeanInterval(x, 500, 99); });
  EXPECT_EQ(one.low, two.low);
  EXPECT_EQ(one.high, two.high);
  const Interval otherSeed = bootstrapMeanInterval(x, 500, 100);
  EXPECT_NE(one.low, otherSeed.low);
}

// SplitMix64 as published (Steele, Lea & Flood 2014; Vigna's reference C), written out here so that the test does
// not lean on the code under test.
std::uint64_t referenceSplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

TEST(SweepStatistics, HashedOnceStreamIsTheThreeRoundDefinition) {
  // The bootstrap hashes (seed, resample) once per resample; every draw, and so every interval in summary.json,
  // must stay what the three-round definition gives: top 53 bits of h(h(seed ^ h(stream)) + counter).
  for (std::uint64_t seed : {0ull, 1ull, 46ull, 0xFFFFFFFFFFFFFFFFull})
    for (std::uint64_t stream : {0ull, 7ull, 1999ull})
      for (std::uint64_t counter : {0ull, 1ull, 299ull, 1ull << 40}) {
        const std::uint64_t bits =
            referenceSplitMix64(referenceSplitMix64(seed ^ referenceSplitMix64(stream)) + counter);
        const double expected = static_cast<double>(bits >> 11) * 0x1.0p-53;
        EXPECT_EQ(UniformStream(seed, stream).at(counter), expected);
        EXPECT_EQ(unitUniform(seed, stream, counter), expected);
      }
}

TEST(SweepStatistics, SummaryLeavesOutUndefinedValues) {
  const double nan = std::nan("");
  const SampleSummary s = summarize({1.0, nan, 3.0, INFINITY, 2.0}, 100, 1);
  EXPECT_EQ(s.count, 3u);
  EXPECT_DOUBLE_EQ(s.mean, 2.0);
  EXPECT_DOUBLE_EQ(s.median, 2.0);
  EXPECT_DOUBLE_EQ(s.minimum, 1.0);
  EXPECT_DOUBLE_EQ(s.maximum, 3.0);
  EXPECT_GE(s.meanInterval.low, 1.0);
  EXPECT_LE(s.meanInterval.high, 3.0);
}

}  // namespace
