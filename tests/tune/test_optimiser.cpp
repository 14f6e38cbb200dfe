// The NLopt wrapper on objectives whose minimum is known in closed form, for every local and global method the
// tuning spec accepts; the history it keeps; determinism for a fixed seed.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include <tbb/global_control.h>

#include "armlab/tune/optimiser.hpp"
#include "armlab/util/error.hpp"

namespace {

using armlab::tune::minimise;
using armlab::tune::OptimiserSettings;

/// ISE of a PD loop on a double integrator, ẍ = −kp x − kd ẋ from x(0) = 1, ẋ(0) = 0: from the Lyapunov equation
/// AᵀP + PA = −diag(1, 0), ∫x² dt = P₁₁ = (kd² + kp) / (2 kp kd); plus a gain penalty ρ kp. For fixed kp the ISE is
/// least at kd = √kp, where it is 1/√kp, so the cost 1/√kp + ρ kp is least at kp* = (2ρ)^(−2/3), kd* = √kp*.
/// With ρ = 1/16: kp* = 4, kd* = 2, cost 0.75.
constexpr double kRho = 1.0 / 16.0;
double pdCost(const std::vector<double>& gains) {
  const double kp = gains[0], kd = gains[1];
  return (kd * kd + kp) / (2.0 * kp * kd) + kRho * kp;
}

OptimiserSettings pdSettings(const std::string& algorithm, int evaluations) {
  OptimiserSettings s;
  s.algorithm = algorithm;
  s.lower = {0.5, 0.2};
  s.upper = {20.0, 10.0};
  s.start = {15.0, 0.5};  // far from the optimum, in the under-damped corner
  s.maxEvaluations = evaluations;
  s.seed = 7;
  s.relativeTolerance = 1e-10;
  return s;
}

struct Case {
  const char* algorithm;
  int evaluations;
  double tolerance;  // on each gain, absolute: the stated accuracy of the method at this budget
};

class ClosedFormOptimum : public ::testing::TestWithParam<Case> {};

TEST_P(ClosedFormOptimum, PdGainsOnADoubleIntegratorReachTheAnalyticMinimum) {
  const Case c = GetParam();
  const auto result = minimise(pdCost, pdSettings(c.algorithm, c.evaluations));
  EXPECT_NEAR(result.best[0], 4.0, c.tolerance) << c.algorithm;
  EXPECT_NEAR(result.best[1], 2.0, c.tolerance) << c.algorithm;
  EXPECT_NEAR(result.bestCost, 0.75, 1e-3) << c.algorithm;
  EXPECT_LE(static_cast<int>(result.evaluations.size()), c.evaluations);
  // The history: the start first, numbered from 1, and the best is the least cost in it.
  ASSERT_FALSE(result.evaluations.empty());
  EXPECT_EQ(result.evaluations.front().parameters, pdSettings(c.algorithm, 1).start);
  double least = INFINITY;
  for (std::size_t i = 0; i < result.evaluations.size(); ++i) {
    EXPECT_EQ(result.evaluations[i].iteration, static_cast<int>(i) + 1);
    least = std::min(least, result.evaluations[i].cost);
  }
  EXPECT_EQ(result.bestCost, least);
}

INSTANTIATE_TEST_SUITE_P(Algorithms, ClosedFormOptimum,
                         ::testing::Values(Case{"LN_BOBYQA", 300, 1e-3}, Case{"LN_NELDERMEAD", 600, 1e-3},
                                           Case{"LN_SBPLX", 600, 1e-3}, Case{"GN_CRS2_LM", 3000, 0.05},
                                           Case{"GN_ISRES", 6000, 0.1}, Case{"GN_DIRECT_L", 3000, 0.05},
                                           Case{"ARMLAB_PSO", 300, 0.1}, Case{"ARMLAB_GA", 300, 0.1}),
                         [](const auto& info) { return std::string(info.param.algorithm); });

TEST(Optimiser, AMinimumOnABoundIsFound) {
  // (x − 5)² + (y + 3)² on [0, 2] × [0, 2]: least at the corner (2, 0).
  OptimiserSettings s;
  s.lower = {0, 0};
  s.upper = {2, 2};
  s.start = {1, 1};
  s.maxEvaluations = 200;
  const auto result = minimise([](const std::vector<double>& x) { return std::pow(x[0] - 5, 2) + std::pow(x[1] + 3, 2); }, s);
  EXPECT_NEAR(result.best[0], 2.0, 1e-6);
  EXPECT_NEAR(result.best[1], 0.0, 1e-6);
}

TEST(Optimiser, AStochasticMethodRepeatsItsEvaluationsForAFixedSeedAndNotForAnother) {
  auto run = [](std::uint64_t seed) {
    OptimiserSettings s = pdSettings("GN_CRS2_LM", 200);
    s.seed = seed;
    return minimise(pdCost, s).evaluations;
  };
  const auto first = run(3), again = run(3), other = run(4);
  ASSERT_EQ(first.size(), again.size());
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(first[i].parameters, again[i].parameters);
    EXPECT_EQ(first[i].cost, again[i].cost);
  }
  bool differs = first.size() != other.size();
  for (std::size_t i = 1; !differs && i < first.size(); ++i) differs = first[i].parameters != other[i].parameters;
  EXPECT_TRUE(differs);
}

TEST(Optimiser, TheBudgetIsNeverExceeded) {
  const auto result = minimise(pdCost, pdSettings("GN_ISRES", 37));
  EXPECT_EQ(result.evaluations.size(), 37u);
  EXPECT_EQ(minimise(pdCost, pdSettings("LN_BOBYQA", 1)).evaluations.size(), 1u);
}

// The workbench's Stop and live plot: a stop asked for after the 5th evaluation ends the run there, with the best
// of those 5 and the reason "STOPPED"; every evaluation is reported once, in order, as it is recorded.
TEST(Optimiser, AStopRequestEndsTheRunWithTheBestSoFarAndEveryEvaluationIsReported) {
  for (const char* algorithm : {"LN_BOBYQA", "GN_CRS2_LM"}) {
    OptimiserSettings settings = pdSettings(algorithm, 200);
    std::vector<armlab::tune::Evaluation> reported;
    settings.onEvaluation = [&](const armlab::tune::Evaluation& e) { reported.push_back(e); };
    settings.stopRequested = [&] { return reported.size() >= 5; };
    const armlab::tune::OptimiserResult result = minimise(pdCost, settings);
    EXPECT_EQ(result.stopReason, "STOPPED") << algorithm;
    ASSERT_EQ(result.evaluations.size(), 5u) << algorithm;
    ASSERT_EQ(reported.size(), 5u) << algorithm;
    double best = reported[0].cost;
    for (std::size_t i = 0; i < 5; ++i) {
      EXPECT_EQ(reported[i].iteration, static_cast<int>(i) + 1);
      EXPECT_EQ(reported[i].parameters, result.evaluations[i].parameters);
      EXPECT_EQ(reported[i].cost, pdCost(reported[i].parameters));
      best = std::min(best, reported[i].cost);
    }
    EXPECT_EQ(result.bestCost, best) << algorithm;
  }
}

TEST(Optimiser, BadSettingsAreRejectedNamingTheProblem) {
  auto message = [](OptimiserSettings s) {
    try {
      minimise(pdCost, s);
    } catch (const armlab::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  OptimiserSettings s = pdSettings("LN_NOSUCH", 10);
  EXPECT_NE(message(s).find("LN_NOSUCH"), std::string::npos);
  s = pdSettings("LN_BOBYQA", 10);
  s.start[0] = 100;
  EXPECT_NE(message(s).find("outside its bounds"), std::string::npos);
  s = pdSettings("LN_BOBYQA", 10);
  s.lower[1] = NAN;
  EXPECT_NE(message(s).find("finite bounds"), std::string::npos);
  s = pdSettings("LN_BOBYQA", 0);
  EXPECT_NE(message(s).find("evaluations"), std::string::npos);
}

TEST(Optimiser, ANonFiniteCostIsALogicErrorNotAResult) {
  EXPECT_THROW(minimise([](const std::vector<double>&) { return NAN; }, pdSettings("LN_BOBYQA", 5)), std::logic_error);
  // Also when NLopt made the call (its C++ wrapper would report a bare "nlopt failure"): the error is ours.
  int calls = 0;
  EXPECT_THROW(minimise([&](const std::vector<double>& x) { return ++calls > 3 ? NAN : pdCost(x); },
                        pdSettings("LN_BOBYQA", 20)),
               std::logic_error);
}

TEST(Optimiser, APopulationMethodKeepsToASmallBudget) {
  // CRS2's first population is 10 (n + 1) = 30 points: a budget of 12 still stops at 12.
  EXPECT_EQ(minimise(pdCost, pdSettings("GN_CRS2_LM", 12)).evaluations.size(), 12u);
}

}  // namespace

// ArmLab's own population methods (NLopt has no particle swarm and no genetic algorithm): a fixed seed gives the
// same history whatever the number of threads the batches are evaluated on (draws happen on the optimising thread,
// costs are recorded in batch order), another seed another history; every point stays in the box; a stop ends the
// run at the end of the batch it was asked in, with the best point seen.
TEST(Optimiser, PopulationMethodsRepeatForASeedOnAnyThreadCountStayInTheBoxAndStopAtABatchEnd) {
  for (const char* algorithm : {"ARMLAB_PSO", "ARMLAB_GA"}) {
    auto run = [&](std::uint64_t seed, int threads) {
      const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
      OptimiserSettings s = pdSettings(algorithm, 250);
      s.seed = seed;
      return minimise(pdCost, s);
    };
    const auto parallel = run(3, 4), serial = run(3, 1), other = run(4, 4);
    ASSERT_EQ(parallel.evaluations.size(), 250u) << algorithm;
    ASSERT_EQ(serial.evaluations.size(), 250u) << algorithm;
    EXPECT_EQ(parallel.stopReason, "MAXEVAL_REACHED") << algorithm;
    bool differs = false;
    for (std::size_t i = 0; i < parallel.evaluations.size(); ++i) {
      EXPECT_EQ(parallel.evaluations[i].parameters, serial.evaluations[i].parameters) << algorithm << " " << i;
      EXPECT_EQ(parallel.evaluations[i].cost, serial.evaluations[i].cost) << algorithm << " " << i;
      differs = differs || parallel.evaluations[i].parameters != other.evaluations[i].parameters;
      const auto& x = parallel.evaluations[i].parameters;
      const OptimiserSettings box = pdSettings(algorithm, 1);
      for (std::size_t j = 0; j < x.size(); ++j) {
        EXPECT_GE(x[j], box.lower[j]) << algorithm;
        EXPECT_LE(x[j], box.upper[j]) << algorithm;
      }
    }
    EXPECT_TRUE(differs) << algorithm;
    // Distinct points: the swarm and the population do not collapse onto the start in their first batch.
    std::set<std::vector<double>> firstBatch;
    for (std::size_t i = 0; i < 12; ++i) firstBatch.insert(parallel.evaluations[i].parameters);
    EXPECT_EQ(firstBatch.size(), 12u) << algorithm;

    OptimiserSettings stopping = pdSettings(algorithm, 250);
    std::size_t reported = 0;
    stopping.onEvaluation = [&](const armlab::tune::Evaluation&) { ++reported; };
    stopping.stopRequested = [&] { return reported >= 20; };
    const auto stopped = minimise(pdCost, stopping);
    EXPECT_EQ(stopped.stopReason, "STOPPED") << algorithm;
    // The first batch is the swarm (12 members for 2 parameters, the start among them), each later batch 12 or 11.
    EXPECT_GE(stopped.evaluations.size(), 20u) << algorithm;
    EXPECT_LE(stopped.evaluations.size(), 36u) << algorithm;
    double least = INFINITY;
    for (const auto& e : stopped.evaluations) least = std::min(least, e.cost);
    EXPECT_EQ(stopped.bestCost, least) << algorithm;
  }
}
