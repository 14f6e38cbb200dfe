// The tuning spec in process: ranges checked against the parameter metadata, groups written so that the tuned
// value is the one in force, a diverging evaluation priced finite, and the robust cost independent of threads.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "armlab/tune/ik_tune_spec.hpp"
#include "armlab/tune/tune_spec.hpp"
#include "armlab/util/error.hpp"

namespace {

using namespace armlab;
using namespace armlab::tune;

std::string errorOf(const std::string& json) {
  try {
    parseTuneSpec(json);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

constexpr const char* kPid =
    R"("base": {"preset": "default", "set": {"controllers[0]": {"kind": "pid", "label": "PID"}}}, "controller": "PID")";

TEST(TuneSpec, ARangeOutsideTheMetadataIsRejectedNamingTheParameterAndItsRange) {
  const std::string message = errorOf(std::string("{") + kPid + R"(, "parameters": [{"name": "kp", "min": -5, "max": 10}]})");
  EXPECT_NE(message.find("parameters[0] (kp)"), std::string::npos) << message;
  EXPECT_NE(message.find("[0, 1e+06]"), std::string::npos) << message;
}

TEST(TuneSpec, UnknownParametersNegativeWeightsAndBadBudgetsAreRejected) {
  EXPECT_NE(errorOf(std::string("{") + kPid + R"(, "parameters": [{"name": "zeta"}]})").find("zeta"), std::string::npos);
  EXPECT_NE(errorOf(std::string("{") + kPid +
                    R"(, "parameters": [{"name": "kp", "max": 10, "start": 5}], "cost": {"rms_torque_weight": -1}})")
                .find("cost.rms_torque_weight"),
            std::string::npos);
  EXPECT_NE(errorOf(std::string("{") + kPid +
                    R"(, "parameters": [{"name": "kp", "max": 1000}], "optimiser": {"evaluations": 2.5}})")
                .find("optimiser.evaluations"),
            std::string::npos);
  EXPECT_NE(errorOf(std::string("{") + kPid + R"(, "parameters": [{"name": "kp", "max": 1000}, {"name": "kp1"}]})")
                .find("set the same gain"),
            std::string::npos);
  // The scenario's own value (400) is outside a narrower range: the start must be given.
  EXPECT_NE(errorOf(std::string("{") + kPid + R"(, "parameters": [{"name": "kp", "max": 100}]})").find("give \"start\""),
            std::string::npos);
}

TEST(TuneSpec, AGroupValueIsTheOneInForceEvenWhenTheBaseSetsItsMembers) {
  const TuneSpec spec = parseTuneSpec(
      R"({"base": {"preset": "default", "set": {"controllers[0].parameters": {"kp1": 30, "kp2": 40}}},
          "controller": "ctc", "parameters": [{"name": "kp", "min": 1, "max": 100}]})");
  EXPECT_EQ(spec.parameters[0].start, 30.0);  // the first member's value
  const Scenario candidate = candidateScenario(spec, {77.0});
  const SimulationSetup setup = buildSimulation(candidate, 0);
  EXPECT_EQ(setup.controller->parameters().value("kp1"), 77.0);
  EXPECT_EQ(setup.controller->parameters().value("kp2"), 77.0);
  ASSERT_EQ(candidate.controllers.size(), 1u);
}

TEST(TuneSpec, ADivergingEvaluationIsAFiniteLargeCost) {
  // kd = 1e6 1/s puts a closed-loop pole at about −1e6 1/s: RK4 at 1 ms is unstable there and the run diverges.
  const TuneSpec spec = parseTuneSpec(
      R"({"base": {"preset": "default"}, "controller": 0, "parameters": [{"name": "kd", "min": 1, "max": 1e6}]})");
  const double diverged = evaluateCost(spec, {1e6});
  EXPECT_TRUE(std::isfinite(diverged));
  EXPECT_EQ(diverged, kDivergedCost);
  const double printed = evaluateCost(spec, {10.0});
  EXPECT_LT(printed, 100.0);
  // The cost of a finished run is the IAE summed over joints.
  const RunResult run = runScenario(candidateScenario(spec, {10.0}), 0);
  EXPECT_EQ(printed, run.metrics.joints[0].iae + run.metrics.joints[1].iae);
}

TEST(TuneSpec, TheWeightsAddTorqueAndChatteringToTheIae) {
  const TuneSpec spec = parseTuneSpec(
      R"({"base": {"preset": "default"}, "controller": 0, "parameters": [{"name": "kp", "min": 1, "max": 100}],
          "cost": {"rms_torque_weight": 0.5, "chattering_weight": 2}})");
  const ScenarioCost cost = scenarioCost(candidateScenario(spec, {25.0}), spec.weights);
  ASSERT_FALSE(cost.diverged);
  EXPECT_GT(cost.rmsTorque, 0);
  EXPECT_EQ(cost.cost, cost.iae + 0.5 * cost.rmsTorque + 2 * cost.chattering);
  EXPECT_EQ(evaluateCost(spec, {25.0}), cost.cost);
}

TEST(TuneSpec, ARobustCostIsTheMeanOrQuantileOverTheDrawsWhateverTheThreadCount) {
  const std::string common =
      R"("base": {"preset": "default"}, "controller": 0, "parameters": [{"name": "kp", "min": 1, "max": 100}],
         "robust": {"factors": [{"path": "perturbations.mass_percent", "distribution": {"kind": "uniform", "min": -30, "max": 30}}],
                    "design": {"samples": 6}, "seed": 5)";
  const TuneSpec mean = parseTuneSpec("{" + common + "}}");
  const TuneSpec high = parseTuneSpec("{" + common + R"(, "statistic": "quantile", "quantile": 1}})");
  // By hand: each draw's scenario, the tuned value set, priced alone.
  std::vector<double> costs;
  for (std::uint64_t i = 0; i < 6; ++i) {
    sweep::SweepSpec draws = mean.robust.draws;
    draws.baseScenarioJson = serializeScenario(candidateScenario(mean, {40.0}));
    costs.push_back(scenarioCost(sweep::scenarioForDraw(draws, i), mean.weights).cost);
  }
  double sum = 0, largest = 0;
  for (double c : costs) sum += c, largest = std::max(largest, c);
  double oneThread = 0;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    oneThread = evaluateCost(mean, {40.0});
  }
  EXPECT_EQ(oneThread, sum / 6.0);
  EXPECT_EQ(evaluateCost(mean, {40.0}), oneThread);
  EXPECT_EQ(evaluateCost(high, {40.0}), largest);
  EXPECT_NE(costs.front(), costs.back());  // the factor really changes the run
  EXPECT_NE(errorOf("{" + common + R"(, "statistic": "quantile", "quantile": 1.5}})").find("robust.quantile"),
            std::string::npos);
}

TEST(TuneSpec, TheShippedSpecsParseAndTuneTheirNamedControllerFromItsPrintedGains) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(ARMLAB_TUNING_DIR)) {
    if (entry.path().extension() != ".json") continue;
    std::ifstream in(entry.path());
    std::stringstream text;
    text << in.rdbuf();
    if (isIkTuneSpec(text.str())) continue;  // an IK run's keys (test_ik_tune_spec.cpp)
    ++count;
    TuneSpec spec;
    ASSERT_NO_THROW(spec = loadTuneSpec(entry.path().string())) << entry.path();
    // No start is given: the printed gains of the base are where each tuning begins.
    const SimulationSetup setup = buildSimulation(candidateScenario(spec, spec.optimiser.start), 0);
    for (const auto& parameter : spec.parameters)
      EXPECT_EQ(setup.controller->parameters().value(parameter.name + "1"), parameter.start) << entry.path();
  }
  EXPECT_GE(count, 8);
}

}  // namespace
