// Trajectories: the thesis's closed forms, their exact derivatives, and user-typed expressions (muparser).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "armlab/trajectory/trajectory.hpp"
#include "armlab/util/error.hpp"

namespace armlab {
namespace {

void expectDerivativesConsistent(const Trajectory& trajectory, double tolerance) {
  TrajectorySample at(trajectory.dof()), plus(trajectory.dof()), minus(trajectory.dof());
  const double h = 1e-5;
  for (double t = 0.0; t < 10.0; t += 0.37) {
    trajectory.evaluate(t, at);
    trajectory.evaluate(t + h, plus);
    trajectory.evaluate(t - h, minus);
    for (int j = 0; j < trajectory.dof(); ++j) {
      EXPECT_NEAR(at.velocity[j], (plus.position[j] - minus.position[j]) / (2 * h), tolerance);
      EXPECT_NEAR(at.acceleration[j], (plus.velocity[j] - minus.velocity[j]) / (2 * h), tolerance);
    }
  }
}

TEST(Trajectory, ThesisTrajectoriesHaveConsistentDerivatives) {
  expectDerivativesConsistent(*makeThesisTrajectory457(), 1e-6);
  expectDerivativesConsistent(*makeThesisTrajectory4103(), 1e-6);
  expectDerivativesConsistent(*makeThesisTrajectory525(), 1e-5);
}

TEST(Trajectory, ThesisFormulasAsPrinted) {
  TrajectorySample s(2);
  const double t = 1.3;
  makeThesisTrajectory4103()->evaluate(t, s);
  EXPECT_NEAR(s.position[0], 0.3 + 0.1 * std::sin(t) + 0.3 * std::sin(1.7 * t) + 0.2 * std::sin(2.9 * t), 1e-15);
  EXPECT_NEAR(s.position[1], 0.4 + 0.1 * std::cos(t) + 0.3 * std::cos(2.9 * t) + 0.2 * std::cos(3.7 * t), 1e-15);
  makeThesisTrajectory457()->evaluate(t, s);
  EXPECT_NEAR(s.position[1], 0.3 + 0.1 * std::cos(t), 1e-15);
  makeThesisTrajectory525()->evaluate(t, s);
  EXPECT_NEAR(s.position[0], std::cos(2 * M_PI * t), 1e-14);
  EXPECT_NEAR(s.position[1], std::sin(2 * M_PI * t), 1e-14);
}

TEST(Trajectory, ExpressionDerivativesMatchAnalyticOnes) {
  const auto trajectory = makeExpressionTrajectory({"0.5*sin(2*t) + 0.1*t^2", "exp(-t)*cos(3*t)"});
  TrajectorySample s(2);
  for (double t = 0.0; t < 5.0; t += 0.31) {
    trajectory->evaluate(t, s);
    EXPECT_NEAR(s.velocity[0], std::cos(2 * t) + 0.2 * t, 1e-8);
    EXPECT_NEAR(s.acceleration[0], -2.0 * std::sin(2 * t) + 0.2, 1e-6);
    const double e = std::exp(-t), c = std::cos(3 * t), sn = std::sin(3 * t);
    EXPECT_NEAR(s.velocity[1], e * (-c - 3 * sn), 1e-8);
    EXPECT_NEAR(s.acceleration[1], e * (c + 3 * sn) + e * (3 * sn - 9 * c), 1e-6);
  }
}

TEST(Trajectory, ExpressionCopiesEvaluateIndependently) {
  const auto a = makeExpressionTrajectory({"t", "2*t"});
  const auto b = a->clone();
  TrajectorySample sa(2), sb(2);
  a->evaluate(1.0, sa);
  b->evaluate(3.0, sb);
  a->evaluate(1.0, sa);
  EXPECT_DOUBLE_EQ(sa.position[1], 2.0);
  EXPECT_DOUBLE_EQ(sb.position[1], 6.0);
}

TEST(Trajectory, MalformedExpressionNamesTheJoint) {
  try {
    makeExpressionTrajectory({"sin(t)", "cos(t"});
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("joint 2"), std::string::npos) << error.what();
  }
  EXPECT_THROW(makeExpressionTrajectory({"unknown_function(t)"}), InputError);
  EXPECT_THROW(makeExpressionTrajectory({"1/0"}), InputError);
  EXPECT_THROW(makeExpressionTrajectory({""}), InputError);
}

TEST(Trajectory, SetpointIsConstant) {
  const auto trajectory = makeSetpointTrajectory(Eigen::Vector2d(0.2, -0.4));
  TrajectorySample s(2);
  trajectory->evaluate(7.0, s);
  EXPECT_EQ(s.position, Eigen::Vector2d(0.2, -0.4));
  EXPECT_EQ(s.velocity.norm(), 0.0);
  EXPECT_THROW(makeSetpointTrajectory(Eigen::Vector2d(std::nan(""), 0.0)), InputError);
}

}  // namespace
}  // namespace armlab

namespace armlab {
namespace {

// The half-step grid sampler (RK4's t, t + h/2, t + h) against evaluate(k·Δ): sums of sines advance by rotation and
// are re-anchored every SineSumGridSampler::kExactEvery points, so the drift must stay at rounding level over a long
// walk, and jumps, repeats and going back must give the same values as evaluating afresh.
void expectSamplerMatchesEvaluate(const Trajectory& trajectory, double spacing, double tolerance) {
  const auto sampler = trajectory.gridSampler(spacing);
  TrajectorySample fromGrid(trajectory.dof()), fromTime(trajectory.dof());
  double worst = 0.0;
  auto compare = [&](std::int64_t k) {
    sampler->sample(k, fromGrid);
    trajectory.evaluate(static_cast<double>(k) * spacing, fromTime);
    for (int j = 0; j < trajectory.dof(); ++j) {
      worst = std::max({worst, std::abs(fromGrid.position[j] - fromTime.position[j]),
                        std::abs(fromGrid.velocity[j] - fromTime.velocity[j]) / 10.0,
                        std::abs(fromGrid.acceleration[j] - fromTime.acceleration[j]) / 100.0});
    }
  };
  for (std::int64_t k = 0; k <= 200001; ++k) compare(k);  // 100 s of RK4 at 1 kHz, every point
  for (std::int64_t k : {7, 7, 6, 150000, 150001, 3}) compare(k);
  EXPECT_LT(worst, tolerance) << trajectory.description();
}

TEST(TrajectoryGridSampler, SumsOfSinesMatchEvaluationOnTheGrid) {
  // evaluate(t) itself rounds the angle ω t: at t = 100 s, ω = 2π that is ulp(628) ≈ 1.1e-13, so the two agree to a
  // few ulps of the angle, not better.
  expectSamplerMatchesEvaluate(*makeThesisTrajectory4103(), 0.5e-3, 4e-13);
  expectSamplerMatchesEvaluate(*makeThesisTrajectory525(), 0.5e-3, 4e-13);
  expectSamplerMatchesEvaluate(*makeThesisTrajectory457(), 0.25e-2, 4e-13);
}

TEST(TrajectoryGridSampler, SkippingPointsGivesTheSamplesOfAWalkThroughEveryPoint) {
  // The sampled-mode simulator asks for every second half-step point (the step points), the every-stage one for all
  // of them: a short step ahead rotates through the points it skips, so both see the same q_d bit for bit, across
  // the re-anchoring points (multiples of kExactEvery) and after a jump.
  const auto trajectory = makeThesisTrajectory4103();
  const auto everyPoint = trajectory->gridSampler(0.5e-3);
  TrajectorySample walked(2), skipped(2);
  for (std::int64_t stride : {2, 3, 7, 64}) {
    const auto skipping = trajectory->gridSampler(0.5e-3);
    int compared = 0;
    for (std::int64_t start : {std::int64_t{0}, std::int64_t{100001}}) {  // from the origin, and after a jump
      for (std::int64_t k = start; k <= start + 1000; ++k) {
        everyPoint->sample(k, walked);
        if ((k - start) % stride != 0) continue;
        skipping->sample(k, skipped);
        ++compared;
        for (int j = 0; j < 2; ++j) {
          ASSERT_EQ(walked.position[j], skipped.position[j]) << "stride " << stride << ", k " << k;
          ASSERT_EQ(walked.velocity[j], skipped.velocity[j]) << "stride " << stride << ", k " << k;
          ASSERT_EQ(walked.acceleration[j], skipped.acceleration[j]) << "stride " << stride << ", k " << k;
        }
      }
    }
    EXPECT_GT(compared, 2 * 1000 / stride);
  }
  // A step of more than kExactEvery points, or back, is evaluated afresh: evaluate(k·Δ) exactly.
  const auto jumping = trajectory->gridSampler(0.5e-3);
  TrajectorySample fromTime(2);
  for (std::int64_t k : {std::int64_t{10}, std::int64_t{75}, std::int64_t{3}, std::int64_t{-5}}) {
    jumping->sample(k, skipped);
    trajectory->evaluate(static_cast<double>(k) * 0.5e-3, fromTime);
    EXPECT_EQ(skipped.position, fromTime.position) << k;
    EXPECT_EQ(skipped.acceleration, fromTime.acceleration) << k;
  }
}

TEST(TrajectoryGridSampler, PairedJointsGiveTheOneJointSamplesBitForBit) {
  // Joints 2g and 2g + 1 with as many terms share one two-lane register (issue 16); an odd joint count is sampled one
  // joint at a time. Each lane must do the one-joint arithmetic exactly: the same pair with a third joint added
  // (one joint per group) must give joints 1 and 2 bit for bit, along RK4's walk, strides, jumps back and ahead and
  // across the re-anchoring points. Three terms and one (the thesis trajectories: their counts are fixed at compile
  // time) and two (any count).
  const std::vector<SineTerm> three{{0.1, 1.0, 0.0}, {0.3, 1.7, 0.2}, {0.2, 2.9, -0.4}};
  const std::vector<SineTerm> threeMore{{0.1, 1.0, 1.5}, {0.3, 2.9, 1.5}, {0.2, 3.7, 1.6}};
  const std::vector<SineTerm> one{{0.7, 6.3, 0.1}}, oneMore{{1.1, 2.2, -0.3}};
  const std::vector<SineTerm> two{{0.4, 0.9, 0.0}, {0.05, 11.0, 0.3}}, twoMore{{0.2, 1.3, 0.5}, {0.1, 7.0, 0.0}};
  int compared = 0;
  for (const auto& [first, second] : {std::pair{three, threeMore}, std::pair{one, oneMore}, std::pair{two, twoMore}}) {
    const auto paired = makeSineSumTrajectory({0.3, 0.4}, {first, second}, "pair");
    const auto single = makeSineSumTrajectory({0.3, 0.4, -0.2}, {first, second, {{0.5, 2.0, 0.0}}}, "three joints");
    const auto pairedSampler = paired->gridSampler(0.5e-3), singleSampler = single->gridSampler(0.5e-3);
    TrajectorySample fromPair(2), fromSingle(3);
    std::vector<std::int64_t> ks;
    for (std::int64_t k = 0; k <= 3000; ++k) ks.push_back(k);
    for (std::int64_t k : {3002, 3004, 3011, 3075, 3074, 10, -7, 100000, 100001, 100063, 100064, 100065}) ks.push_back(k);
    for (std::int64_t k : ks) {
      pairedSampler->sample(k, fromPair);
      singleSampler->sample(k, fromSingle);
      for (int j = 0; j < 2; ++j) {
        ASSERT_EQ(fromPair.position[j], fromSingle.position[j]) << "k " << k << ", joint " << j;
        ASSERT_EQ(fromPair.velocity[j], fromSingle.velocity[j]) << "k " << k << ", joint " << j;
        ASSERT_EQ(fromPair.acceleration[j], fromSingle.acceleration[j]) << "k " << k << ", joint " << j;
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, 9000);
}

TEST(TrajectoryGridSampler, OtherTrajectoriesAreEvaluatedOnTheGrid) {
  const auto expression = makeExpressionTrajectory({"0.2*t^2", "sin(3*t)"});
  const auto sampler = expression->gridSampler(1e-3);
  TrajectorySample fromGrid(2), fromTime(2);
  for (std::int64_t k : {0, 1, 1, 2, 10, 9, 1000}) {
    sampler->sample(k, fromGrid);
    expression->evaluate(static_cast<double>(k) * 1e-3, fromTime);
    EXPECT_EQ(fromGrid.position, fromTime.position);
    EXPECT_EQ(fromGrid.acceleration, fromTime.acceleration);
  }
  EXPECT_THROW(expression->gridSampler(0.0), InputError);
  EXPECT_THROW(makeThesisTrajectory4103()->gridSampler(-1.0), InputError);
}

}  // namespace
}  // namespace armlab
