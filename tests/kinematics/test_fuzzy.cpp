// The Mamdani engine of the PD-like fuzzy IK (thesis §3.2, C4, E7) and its interval type-2 extension (issue 15).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "armlab/ik/fuzzy.hpp"
#include "armlab/util/error.hpp"

namespace armlab {
namespace {

TEST(FuzzyRules, Table31IsClippedIndexSum) {
  // thesis C4: Table 3.1 is the output index clip(i + j − 2) with NB..PB = 0..4.
  const auto table = thesisRuleTable31();
  ASSERT_EQ(table.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    ASSERT_EQ(table[static_cast<std::size_t>(i)].size(), 5u);
    for (int j = 0; j < 5; ++j) EXPECT_EQ(table[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)], std::clamp(i + j - 2, 0, 4));
  }
}

TEST(TriangularMembership, Equation36WithPeakAtB) {
  // thesis E7: f(x; a, b, c) peaks at b.
  const TriangularMembership set{-0.5, 0.0, 0.5};
  EXPECT_DOUBLE_EQ(membershipDegree(set, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(membershipDegree(set, -0.5), 0.0);
  EXPECT_DOUBLE_EQ(membershipDegree(set, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(membershipDegree(set, 0.25), 0.5);
  EXPECT_DOUBLE_EQ(membershipDegree(set, -0.125), 0.75);
  EXPECT_DOUBLE_EQ(membershipDegree(set, 0.9), 0.0);
  const TriangularMembership leftShoulder{-1.0, -1.0, -0.5};
  EXPECT_DOUBLE_EQ(membershipDegree(leftShoulder, -3.0), 1.0);
  EXPECT_DOUBLE_EQ(membershipDegree(leftShoulder, -0.75), 0.5);
}

TEST(FuzzyPdInference, RuleCentresGiveTheTableOutputs) {
  // At the peak of input sets (i, j) only rule (i, j) fires, so the output is the peak of its consequent.
  const FuzzyPdInference inference = FuzzyPdInference::thesisTable31();
  const double peaks[5] = {-1.0, -0.5, 0.0, 0.5, 1.0};
  const auto table = thesisRuleTable31();
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) {
      EXPECT_NEAR(inference.evaluate(peaks[i], peaks[j]), peaks[table[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)]], 1e-15);
    }
  }
}

TEST(FuzzyPdInference, OddSymmetricMonotoneAndBounded) {
  // Monotonicity in ė is what makes the algebraic loop of C5 uniquely solvable (closed_loop_ik.cpp).
  const FuzzyPdInference inference = FuzzyPdInference::thesisTable31();
  for (double e = -1.2; e <= 1.2; e += 0.01) {
    double previous = -2.0;
    for (double ed = -1.2; ed <= 1.2; ed += 0.01) {
      const double u = inference.evaluate(e, ed);
      EXPECT_NEAR(u, -inference.evaluate(-e, -ed), 1e-12);
      EXPECT_GE(u, previous - 1e-12) << "e = " << e << ", ė = " << ed;
      EXPECT_LE(std::abs(u), 1.0 + 1e-12);
      EXPECT_GE(inference.evaluate(e + 0.01, ed), u - 1e-12);
      previous = u;
    }
  }
}

TEST(FuzzyPdInference, FivePartitionIsTable31AtOneHalfAndAnOrderedPartitionOfUnityElsewhere) {
  const FuzzyPdInference thesis = FuzzyPdInference::thesisTable31();
  const FuzzyPdInference half = FuzzyPdInference::fivePartition(0.5, 0.5, 0.5);
  for (double e = -1.2; e <= 1.2; e += 0.01)
    for (double d = -1.2; d <= 1.2; d += 0.01) ASSERT_EQ(half.evaluate(e, d), thesis.evaluate(e, d)) << e << " " << d;
  for (double a : {0.05, 0.3, 0.77, 0.95}) {
    const FuzzyPdInference tuned = FuzzyPdInference::fivePartition(a, 1 - a, a);
    for (const auto* sets : {&tuned.input1Sets(), &tuned.input2Sets()}) {
      for (std::size_t k = 1; k < sets->size(); ++k) EXPECT_LT((*sets)[k - 1].peak, (*sets)[k].peak) << a;
      // Feet on the neighbours' peaks: the degrees sum to one everywhere in the universe (Ruspini partition).
      for (double x = -1.0; x <= 1.0; x += 0.001) {
        double sum = 0;
        for (const auto& set : *sets) sum += membershipDegree(set, x);
        ASSERT_NEAR(sum, 1.0, 1e-12) << a << " " << x;
      }
    }
    // The rule centres give the table's outputs: at (peak_i, peak_j) only rule (i, j) fires.
    for (std::size_t i = 0; i < 5; ++i)
      for (std::size_t j = 0; j < 5; ++j)
        EXPECT_EQ(tuned.evaluate(tuned.input1Sets()[i].peak, tuned.input2Sets()[j].peak),
                  tuned.outputPeaks()[static_cast<std::size_t>(tuned.rule(i, j))]);
    EXPECT_NEAR(tuned.evaluate(0.4, -0.2), -tuned.evaluate(-0.4, 0.2), 1e-15);  // odd symmetry kept
  }
  for (double bad : {0.0, 1.0, -0.2, std::nan("")})
    EXPECT_THROW(FuzzyPdInference::fivePartition(bad, 0.5, 0.5), InputError) << bad;
}

TEST(FuzzyPdInference, RejectsMalformedRuleBases) {
  const std::vector<TriangularMembership> sets = {{-1, -1, 0}, {-1, 0, 1}, {0, 1, 1}};
  EXPECT_THROW(FuzzyPdInference(sets, sets, {-1, 0, 1}, {{0, 1, 2}, {0, 1, 2}}), InputError);
  EXPECT_THROW(FuzzyPdInference(sets, sets, {-1, 0, 1}, {{0, 1, 2}, {0, 1, 2}, {0, 1, 3}}), InputError);
  EXPECT_THROW(FuzzyPdInference({}, sets, {-1, 0, 1}, {}), InputError);
  EXPECT_NO_THROW(FuzzyPdInference(sets, sets, {-1, 0, 1}, {{0, 0, 1}, {0, 1, 2}, {1, 2, 2}}));
}

}  // namespace
}  // namespace armlab

namespace armlab {
namespace {

// Issue 15 item 3: the interval type-2 extension of the engine.

TEST(IntervalType2Membership, BracketsTheTypeOneSetAndCollapsesAtZeroFootprint) {
  const FuzzyPdInference typeOne = FuzzyPdInference::thesisTable31();
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> input(-1.5, 1.5), footprint(0.0, 0.249);
  for (int trial = 0; trial < 2000; ++trial) {
    const double x = input(random), delta = footprint(random);
    for (const TriangularMembership& set : typeOne.input1Sets()) {
      const double mu = membershipDegree(set, x);
      const IntervalMembership blurred = intervalMembershipDegree(set, delta, x);
      EXPECT_LE(blurred.lower, mu);
      EXPECT_GE(blurred.upper, mu);
      const IntervalMembership exact = intervalMembershipDegree(set, 0.0, x);
      EXPECT_EQ(exact.lower, mu);
      EXPECT_EQ(exact.upper, mu);
    }
  }
}

TEST(IntervalType2FuzzyPd, ZeroFootprintIsTypeOneBitForBit) {
  // With δ = 0 the lower and upper strengths are the type-1 ones summed in the same order, every KM switch point
  // gives the one centre average Σ F c / Σ F, and (y + y)/2 = y exactly: equality, not a tolerance.
  const FuzzyPdInference typeOne = FuzzyPdInference::thesisTable31();
  const IntervalType2FuzzyPd typeTwo(typeOne, 0.0);
  long compared = 0;
  for (double e = -1.2; e <= 1.2; e += 0.0125) {
    for (double ed = -1.2; ed <= 1.2; ed += 0.0125, ++compared) {
      ASSERT_EQ(typeTwo.evaluate(e, ed), typeOne.evaluate(e, ed)) << "e = " << e << ", ė = " << ed;
    }
  }
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> input(-1.0, 1.0);
  for (int trial = 0; trial < 20000; ++trial, ++compared) {
    const double e = input(random), ed = input(random);
    ASSERT_EQ(typeTwo.evaluate(e, ed), typeOne.evaluate(e, ed)) << "e = " << e << ", ė = " << ed;
  }
  EXPECT_GT(compared, 40000);
}

TEST(IntervalType2FuzzyPd, IntervalContainsTypeOneAndIsOddSymmetric) {
  const FuzzyPdInference typeOne = FuzzyPdInference::thesisTable31();
  std::mt19937_64 random(13);
  std::uniform_real_distribution<double> input(-1.2, 1.2);
  for (double delta : {0.05, 0.1, 0.2, 0.249}) {
    const IntervalType2FuzzyPd typeTwo(typeOne, delta);
    for (int trial = 0; trial < 3000; ++trial) {
      const double e = input(random), ed = input(random);
      const TypeReducedInterval interval = typeTwo.evaluateInterval(e, ed);
      // The type-1 strengths lie inside every interval [f̲, f̄], so their average lies inside [y_l, y_r].
      EXPECT_LE(interval.left, typeOne.evaluate(e, ed) + 1e-12);
      EXPECT_GE(interval.right, typeOne.evaluate(e, ed) - 1e-12);
      EXPECT_NEAR(typeTwo.evaluate(e, ed), -typeTwo.evaluate(-e, -ed), 1e-12);
      EXPECT_LE(std::abs(typeTwo.evaluate(e, ed)), 1.0 + 1e-12);
    }
  }
}

TEST(KarnikMendel, MatchesBruteForceEnumerationOfSwitchPoints) {
  std::mt19937_64 random(20261220);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const int count = 1 + static_cast<int>(random() % FuzzyPdInference::kMaxSets);
    std::array<double, FuzzyPdInference::kMaxSets> centres{}, lower{}, upper{};
    double centre = -2.0 + unit(random);
    for (int k = 0; k < count; ++k) {
      centres[static_cast<std::size_t>(k)] = centre;
      centre += 0.01 + unit(random);  // strictly increasing
      // Many zeros on purpose: rules that do not fire, and lower strengths that vanish where upper ones do not.
      const double a = unit(random) < 0.3 ? 0.0 : unit(random);
      const double b = unit(random) < 0.5 ? 0.0 : a * unit(random);
      upper[static_cast<std::size_t>(k)] = a;
      lower[static_cast<std::size_t>(k)] = b;
    }
    const TypeReducedInterval km = karnikMendel(lower.data(), upper.data(), centres.data(), count);
    const TypeReducedInterval exact = typeReduceByEnumeration(lower.data(), upper.data(), centres.data(), count);
    ASSERT_TRUE(std::isfinite(km.left) && std::isfinite(km.right)) << "trial " << trial;
    ASSERT_NEAR(km.left, exact.left, 1e-12) << "trial " << trial;
    ASSERT_NEAR(km.right, exact.right, 1e-12) << "trial " << trial;
    ASSERT_LE(km.left, km.right + 1e-12);
    ASSERT_LE(km.iterations, 2 * (count + 2));
    ++checked;
  }
  EXPECT_EQ(checked, 20000);
}

TEST(IntervalType2FuzzyPd, RejectsFootprintsOutsideTheirRange) {
  const FuzzyPdInference typeOne = FuzzyPdInference::thesisTable31();
  EXPECT_DOUBLE_EQ(IntervalType2FuzzyPd::footprintLimit(typeOne), 0.25);
  EXPECT_THROW(IntervalType2FuzzyPd(typeOne, -0.01), InputError);
  EXPECT_THROW(IntervalType2FuzzyPd(typeOne, 0.25), InputError);
  EXPECT_THROW(IntervalType2FuzzyPd(typeOne, std::nan("")), InputError);
  EXPECT_NO_THROW(IntervalType2FuzzyPd(typeOne, 0.2499));
}

}  // namespace
}  // namespace armlab
