// The Mamdani engine of the PD-like fuzzy IK (thesis §3.2, C4, E7).
#include <gtest/gtest.h>

#include <algorithm>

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

TEST(FuzzyPdInference, RejectsMalformedRuleBases) {
  const std::vector<TriangularMembership> sets = {{-1, -1, 0}, {-1, 0, 1}, {0, 1, 1}};
  EXPECT_THROW(FuzzyPdInference(sets, sets, {-1, 0, 1}, {{0, 1, 2}, {0, 1, 2}}), InputError);
  EXPECT_THROW(FuzzyPdInference(sets, sets, {-1, 0, 1}, {{0, 1, 2}, {0, 1, 2}, {0, 1, 3}}), InputError);
  EXPECT_THROW(FuzzyPdInference({}, sets, {-1, 0, 1}, {}), InputError);
  EXPECT_NO_THROW(FuzzyPdInference(sets, sets, {-1, 0, 1}, {{0, 0, 1}, {0, 1, 2}, {1, 2, 2}}));
}

}  // namespace
}  // namespace armlab
