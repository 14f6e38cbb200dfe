// Tuning a closed-loop IK run (issue 15, item 4: the fuzzy membership functions and the IK constants) through the
// dynamics tuning's optimiser: a closed-form optimum found, membership tuning that improves on Table 3.1 inside its
// bounds with ordered sets, a tuned scenario that reproduces its cost, and bad specifications named.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <tbb/global_control.h>

#include <nlohmann/json.hpp>

#include "armlab/ik/closed_loop_ik.hpp"
#include "armlab/ik/ik_scenario.hpp"
#include "armlab/kinematics/models.hpp"
#include "armlab/sweep/statistics.hpp"
#include "armlab/sweep/sweep_spec.hpp"
#include "armlab/tune/ik_tune_spec.hpp"
#include "armlab/util/error.hpp"

namespace {

using namespace armlab;
using namespace armlab::tune;

std::string errorOf(const std::string& json) {
  try {
    parseIkTuneSpec(json);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// A SCARA target that differs from the start only in z: d3 alone moves (∂z/∂d3 = 1, E10; the other rows have no d3
// column), and the pseudo-inverse loop q̇ = J⁺ K e gives ė_z = −K e_z exactly, e_z(t) = e0 exp(−K t). Then
//   IAE = e0 (1 − exp(−K T)) / K   and   Σ_j max|q̇_j| = K e0 (at t = 0),
// so IAE + w Σ max|q̇| is minimal at K* = 1/√w (at K* = 10, T = 2 s: exp(−K T) ≈ 2e-9 is nothing) with the cost
// 2 e0 √w. RK4 and the trapezoidal IAE shift this by a relative (K h)²/12 ≈ 3e-5 at h = 2 ms.
std::string scaraZSpec(double e0, double weight, const std::string& algorithm) {
  const KinematicChain chain = makeKinematicModel("scara");
  const std::vector<TaskAxis> axes = defaultTaskAxes(chain);
  KinematicData data(chain);
  Vector q0(4);
  q0 << 0.3, 1.0, 2.0, 0.0;
  Vector x(4);
  Matrix jacobian(4, 4);
  taskCoordinates(chain, axes, q0, data, x, jacobian);
  x[2] += e0;
  nlohmann::json spec = {
      {"name", "scara_z_gain"},
      {"ik", {{"scenario", {{"model", "scara"}, {"method", "pseudo_inverse"}, {"q0", {0.3, 1.0, 2.0, 0.0}},
                            {"duration", 2}, {"step", 2e-3}, {"gain", 2},
                            {"trajectory", {{"kind", "point"}, {"point", {x[0], x[1], x[2], x[3]}}}}}}}},
      {"parameters", {{{"name", "gain"}, {"min", 1}, {"max", 50}}}},
      {"cost", {{"joint_rate_weight", weight}}},
      {"optimiser", {{"algorithm", algorithm}, {"evaluations", 100}, {"relative_tolerance", 1e-8}}}};
  return spec.dump();
}

TEST(IkTuning, FindsTheClosedFormOptimumOfTheClikGainOnAPureZMove) {
  const double e0 = 0.1, weight = 0.01;  // K* = 10 1/s, cost 2 e0 √w = 0.02
  for (const char* algorithm : {"LN_BOBYQA", "LN_SBPLX"}) {  // local methods: the optimum to 0.5 % in 100 calls
    const IkTuneSpec spec = parseIkTuneSpec(scaraZSpec(e0, weight, algorithm));
    // The cost model itself, at a point away from the optimum.
    const IkScenarioCost at4 = ikScenarioCost(ikCandidateScenario(spec, {4.0}), spec.weights);
    ASSERT_FALSE(at4.diverged);
    EXPECT_NEAR(at4.iae, e0 * (1 - std::exp(-4.0 * 2)) / 4.0, 1e-4 * e0 / 4.0) << algorithm;
    EXPECT_NEAR(at4.peakJointRate, 4.0 * e0, 1e-9) << algorithm;
    const OptimiserResult result = minimise([&](const std::vector<double>& v) { return evaluateIkCost(spec, v); },
                                            spec.optimiser);
    EXPECT_NEAR(result.best[0], 1.0 / std::sqrt(weight), 0.005 * 10.0) << algorithm;  // within 0.5 %
    EXPECT_NEAR(result.bestCost, 2 * e0 * std::sqrt(weight), 1e-4 * 0.02) << algorithm;
    for (const Evaluation& e : result.evaluations) {
      EXPECT_GE(e.parameters[0], 1.0);
      EXPECT_LE(e.parameters[0], 50.0);
    }
  }
}

// The §3.2.1 experiment (planar arm, (0.5, 0.5) to (−0.5, 0.8)), shortened to 3 s for a unit test.
std::string membershipSpec(const std::string& method, const std::string& extraScenario, int evaluations) {
  return R"({"name": "membership", "ik": {"scenario": {"model": "planar_2link", "method": ")" + method +
         R"(", "q0": [0.5, 0.5], "duration": 3, "step": 1e-3,
             "trajectory": {"kind": "point", "point": [-0.5, 0.8]})" + extraScenario + R"(}},
      "parameters": [{"name": "fuzzy.membership.error_peak", "min": 0.25, "max": 0.75},
                     {"name": "fuzzy.membership.rate_peak", "min": 0.25, "max": 0.75},
                     {"name": "fuzzy.membership.output_peak", "min": 0.25, "max": 0.75}],
      "cost": {"joint_rate_weight": 0.05, "chattering_weight": 1},
      "optimiser": {"algorithm": "LN_BOBYQA", "evaluations": )" + std::to_string(evaluations) + "}}";
}

TEST(IkTuning, MembershipTuningImprovesOnTable31InsideItsBoundsAndTheTunedScenarioReproducesTheCost) {
  for (const std::string method : {"fuzzy_pd", "fuzzy_pd_t2"}) {
    const IkTuneSpec spec = parseIkTuneSpec(membershipSpec(method, "", 30));
    EXPECT_EQ(spec.optimiser.start, (std::vector<double>{0.5, 0.5, 0.5}));  // Table 3.1's sets are the start
    const OptimiserResult result = minimise([&](const std::vector<double>& v) { return evaluateIkCost(spec, v); },
                                            spec.optimiser);
    const double table31 = result.evaluations.front().cost;
    EXPECT_LT(result.bestCost, 0.95 * table31) << method;
    for (const Evaluation& e : result.evaluations)
      for (std::size_t p = 0; p < 3; ++p) {
        EXPECT_GE(e.parameters[p], 0.25);
        EXPECT_LE(e.parameters[p], 0.75);
      }
    // The tuned scenario is an ordinary IK scenario; its run is the best evaluation's, bit for bit.
    const std::string tuned = ikCandidateScenario(spec, result.best);
    const IkScenario scenario = parseIkScenario(tuned);
    EXPECT_EQ(scenario.options.fuzzyErrorPeak, result.best[0]);
    EXPECT_EQ(scenario.options.fuzzyOutputPeak, result.best[2]);
    const FuzzyPdInference sets = FuzzyPdInference::fivePartition(
        scenario.options.fuzzyErrorPeak, scenario.options.fuzzyRatePeak, scenario.options.fuzzyOutputPeak);
    for (std::size_t k = 1; k < 5; ++k) EXPECT_LT(sets.input1Sets()[k - 1].peak, sets.input1Sets()[k].peak);
    const IkScenarioCost again = ikScenarioCost(tuned, spec.weights);
    EXPECT_EQ(again.cost, result.bestCost) << method;
    EXPECT_EQ(again.cost, again.iae + 0.05 * again.peakJointRate + 1.0 * again.chattering);
  }
}

TEST(IkTuning, BadSpecificationsAreRefusedByTheirKey) {
  const std::string base =
      R"("ik": {"scenario": {"model": "planar_2link", "method": "fuzzy_pd_t2", "q0": [0.5, 0.5], "duration": 1,
                             "step": 1e-3, "trajectory": {"kind": "point", "point": [-0.5, 0.8]}}})";
  EXPECT_NE(errorOf("{" + base + R"(, "parameters": [{"name": "fuzzy.width", "min": 0, "max": 1}]})")
                .find("\"fuzzy.width\" is not a tunable IK scenario key"),
            std::string::npos);
  EXPECT_NE(errorOf("{" + base + R"(, "parameters": [{"name": "fuzzy.ke", "max": 1}]})").find("min and max are required"),
            std::string::npos);
  // Text that is no JSON object, and a number beyond double's range, are bad input with the tune prefix.
  EXPECT_EQ(errorOf("{" + base).rfind("tune: malformed JSON: ", 0), 0u);
  EXPECT_EQ(errorOf("{" + base + R"(, "optimiser": {"evaluations": 1e999}})").rfind("tune: a number overflows: ", 0), 0u);
  EXPECT_EQ(errorOf("[]"), "tune: the specification must be a JSON object");
  // δ = 0.1 (the default footprint) needs a in (0.2, 0.8): the corner a = 0.1 is named.
  const std::string corner =
      errorOf("{" + base + R"(, "parameters": [{"name": "fuzzy.membership.error_peak", "min": 0.1, "max": 0.5}]})");
  EXPECT_NE(corner.find("corner fuzzy.membership.error_peak = 0.1"), std::string::npos) << corner;
  EXPECT_NE(corner.find("fuzzy.footprint"), std::string::npos) << corner;
  const std::string one =
      errorOf("{" + base + R"(, "parameters": [{"name": "fuzzy.membership.output_peak", "min": 0.3, "max": 1}]})");
  EXPECT_NE(one.find("fuzzy.membership.output_peak = 1 is outside (0, 1)"), std::string::npos) << one;
  EXPECT_NE(errorOf("{" + base + R"(, "parameters": [{"name": "gain", "min": 1, "max": 5}], "cost": {"torque": 1}})")
                .find("torque"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"ik": {"scenario": {"model": "nope"}}, "parameters": [{"name": "gain", "min": 1, "max": 5}]})")
                .find("tune: ik:"),
            std::string::npos);
}

TEST(IkTuning, AStoppedRunIsAFiniteLargeCost) {
  // K = 1e6 1/s with a 1 ms step: the explicit loop is unstable (K h = 1000) and the state leaves the finite range.
  nlohmann::json json = nlohmann::json::parse(scaraZSpec(0.1, 0.01, "LN_BOBYQA"));
  json["parameters"][0]["max"] = 1e6;
  const IkTuneSpec spec = parseIkTuneSpec(json.dump());
  EXPECT_EQ(evaluateIkCost(spec, {1e6}), kDivergedCost);
}

// The SCARA task coordinates at q0 = (0.3, 1.0, d3, 0): the z-move's start, with d3 drawn in the robust tests.
Vector scaraTaskAt(double d3) {
  const KinematicChain chain = makeKinematicModel("scara");
  KinematicData data(chain);
  Vector q0(4);
  q0 << 0.3, 1.0, d3, 0.0;
  Vector x(4);
  Matrix jacobian(4, 4);
  taskCoordinates(chain, defaultTaskAxes(chain), q0, data, x, jacobian);
  return x;
}

std::string withRobust(const std::string& specJson, const std::string& robustJson) {
  nlohmann::json json = nlohmann::json::parse(specJson);
  json["robust"] = nlohmann::json::parse(robustJson);
  return json.dump();
}

// The closed-form z-move above with the start's d3 drawn (so e0_i = z_d − z(q0_i) varies over the draws): each draw
// costs |e0_i| (1/K + w K), so the mean is mean|e0_i| (1/K + w K) and the type-7 quantile q|e0| (1/K + w K) (a common
// positive factor commutes with the order statistics). Both are minimal at the nominal K* = 1/√w, with the costs
// 2 √w mean|e0| and 2 √w q|e0|: the robust cost is the draws' statistic, not any one draw's.
TEST(IkTuning, ARobustCostOverTheStartConfigurationIsTheMeanOrQuantileWithTheClosedFormOptimum) {
  const double e0 = 0.1, weight = 0.01;
  const double zTarget = scaraTaskAt(2.0)[2] + e0;
  const std::string robust =
      R"({"factors": [{"path": "q0[2]", "distribution": {"kind": "uniform", "min": 1.95, "max": 2.05}}],
          "design": {"samples": 7, "latin_hypercube": true}, "seed": 3)";
  for (const std::string statistic : {R"("statistic": "mean")", R"("statistic": "quantile", "quantile": 0.8)"}) {
    const IkTuneSpec spec = parseIkTuneSpec(withRobust(scaraZSpec(e0, weight, "LN_BOBYQA"), robust + ", " + statistic + "}"));
    ASSERT_TRUE(spec.robust.enabled);
    ASSERT_EQ(spec.robust.draws.drawCount(), 7u);
    // |e0_i| from the sweep engine's own draws of d3.
    std::vector<double> errors;
    for (std::uint64_t i = 0; i < 7; ++i)
      errors.push_back(std::fabs(zTarget - scaraTaskAt(sweep::drawValues(spec.robust.draws, i)[0])[2]));
    double mean = 0;
    for (double e : errors) mean += e / 7.0;
    std::sort(errors.begin(), errors.end());
    const double expectedError = spec.robust.statistic == RobustStatistic::Mean
                                     ? mean
                                     : sweep::quantileOfSorted(errors, spec.robust.quantile);
    EXPECT_GT(errors.back(), 1.5 * errors.front()) << "the draws do not spread the start";
    // The statistic at one K, against the closed form and against the draws priced one by one in one thread.
    const double at4 = evaluateIkCost(spec, {4.0});
    EXPECT_NEAR(at4, expectedError * ((1 - std::exp(-4.0 * 2)) / 4.0 + weight * 4.0), 1e-4 * at4) << statistic;
    {
      tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
      EXPECT_EQ(evaluateIkCost(spec, {4.0}), at4) << "the thread count changed the robust cost";
    }
    const OptimiserResult result =
        minimise([&](const std::vector<double>& v) { return evaluateIkCost(spec, v); }, spec.optimiser);
    EXPECT_NEAR(result.best[0], 1.0 / std::sqrt(weight), 0.005 * 10.0) << statistic;
    EXPECT_NEAR(result.bestCost, 2 * expectedError * std::sqrt(weight), 1e-4 * 2 * expectedError * std::sqrt(weight))
        << statistic;
  }
}

// Target noise enters the loop as K ν (q̇ = J⁺ K (x_d + ν − x)): every term it adds to the cost, the joint-rate
// peaks K |J⁺(e + ν)| and the noise-driven tracking error, grows with K, so tuned over noise draws (levels and seeds)
// the CLIK gain must come out below the noise-free optimum K* = 1/√w = 10, and the mean cost above the noise-free one.
TEST(IkTuning, TunedOverTargetNoiseDrawsTheClikGainComesOutBelowTheNoiseFreeOptimum) {
  const double e0 = 0.1, weight = 0.01;
  const IkTuneSpec nominal = parseIkTuneSpec(scaraZSpec(e0, weight, "LN_BOBYQA"));
  const IkTuneSpec robust = parseIkTuneSpec(withRobust(scaraZSpec(e0, weight, "LN_BOBYQA"), R"(
      {"factors": [{"path": "noise.target", "distribution": {"kind": "uniform", "min": 0.002, "max": 0.01}},
                   {"path": "noise.seed", "distribution": {"kind": "uniform", "min": 1, "max": 1e6}, "integer": true}],
       "design": {"samples": 8}, "seed": 1})"));
  const auto tune = [](const IkTuneSpec& spec) {
    return minimise([&](const std::vector<double>& v) { return evaluateIkCost(spec, v); }, spec.optimiser);
  };
  const OptimiserResult clean = tune(nominal), noisy = tune(robust);
  EXPECT_NEAR(clean.best[0], 10.0, 0.05);
  EXPECT_LT(noisy.best[0], 0.9 * clean.best[0]) << "noise should lower the tuned gain";
  EXPECT_GT(noisy.best[0], 1.0) << "the robust optimum sits on the lower bound: the test no longer measures a trade-off";
  EXPECT_GT(noisy.bestCost, clean.bestCost);
  // The robust optimum is better over the draws than the nominal gain is.
  EXPECT_LT(noisy.bestCost, evaluateIkCost(robust, clean.best));
}

TEST(IkTuning, BadRobustSettingsAreRefusedByTheirKey) {
  const std::string spec = scaraZSpec(0.1, 0.01, "LN_BOBYQA");
  const auto robustError = [&](const std::string& robust) { return errorOf(withRobust(spec, robust)); };
  const auto factor = [](const std::string& path, const std::string& distribution, const std::string& extra = "") {
    return R"({"factors": [{"path": ")" + path + R"(", "distribution": )" + distribution + extra +
           R"(}], "design": {"samples": 4})";
  };
  const std::string uniform01 = R"({"kind": "uniform", "min": 0, "max": 0.01})";
  std::string e = robustError(factor("gain", R"({"kind": "uniform", "min": 1, "max": 2})") + "}");
  EXPECT_NE(e.find("robust.factors[0] (gain): the key is tuned"), std::string::npos) << e;
  e = robustError(factor("noise.seed", R"({"kind": "uniform", "min": 1, "max": 100})", R"(, "integer": true)") + "}");
  EXPECT_NE(e.find("(noise.seed): the scenario has no noise"), std::string::npos) << e;
  EXPECT_EQ(robustError(R"({"factors": [{"path": "noise.seed", "distribution": {"kind": "uniform", "min": 1, "max": 100},
                                         "integer": true},
                                        {"path": "noise.joints", "distribution": )" + uniform01 + R"(}],
                            "design": {"samples": 4}})"),
            "no error");
  e = robustError(factor("q0[7]", uniform01) + "}");
  EXPECT_NE(e.find("tune: robust: factors[0] (q0[7]"), std::string::npos) << e;
  EXPECT_NE(e.find("index 7 is out of range"), std::string::npos) << e;
  e = robustError(factor("noise.target", R"({"kind": "uniform", "min": -1, "max": 0.01})") + "}");
  EXPECT_NE(e.find("tune: robust: factors[0] (noise.target"), std::string::npos) << e;
  EXPECT_NE(e.find("noise.target = -1"), std::string::npos) << e;
  e = robustError(factor("fuzzy.width", uniform01) + "}");
  EXPECT_NE(e.find("IK scenario: unknown key \"fuzzy.width\""), std::string::npos) << e;
  e = robustError(factor("noise.target", uniform01) + R"(, "statistic": "quantile"})");
  EXPECT_NE(e.find("tune: robust.quantile is required"), std::string::npos) << e;
  e = robustError(factor("noise.target", uniform01) + R"(, "statistic": "median"})");
  EXPECT_NE(e.find("tune: robust.statistic must be"), std::string::npos) << e;
  e = robustError(R"({"design": {"samples": 4}})");
  EXPECT_NE(e.find("tune: robust: factors must be an array"), std::string::npos) << e;
  e = robustError(factor("noise.target", uniform01) + R"(, "samples": 3})");
  EXPECT_NE(e.find("samples"), std::string::npos) << e;
  // A key the method does not read is refused for the tuning itself, naming the method and its keys.
  nlohmann::json unused = nlohmann::json::parse(spec);
  unused["parameters"][0]["name"] = "smc.kp";
  unused["parameters"][0]["start"] = 2;
  e = errorOf(unused.dump());
  EXPECT_NE(e.find("method pseudo_inverse does not use this key (its tunable keys: gain)"), std::string::npos) << e;
}

TEST(IkTuning, TheTunableKeysOfAScenarioAreThoseItsMethodReads) {
  IkScenario scenario;
  scenario.options.method = ClosedLoopMethod::fuzzy_pd_t2;
  scenario.options.fuzzyOutputPeak = 0.4;
  const std::vector<IkTunableValue> fuzzy = ikTunableParametersOf(scenario);
  ASSERT_GE(fuzzy.size(), 4u);
  EXPECT_EQ(fuzzy[0].key.name, "fuzzy.membership.error_peak");
  EXPECT_EQ(fuzzy[2].key.name, "fuzzy.membership.output_peak");
  EXPECT_EQ(fuzzy[2].current, 0.4);
  bool footprint = false;
  for (const auto& k : fuzzy) footprint = footprint || k.key.name == "fuzzy.footprint";
  EXPECT_TRUE(footprint);
  scenario.options.method = ClosedLoopMethod::fuzzy_pd;
  for (const auto& k : ikTunableParametersOf(scenario)) EXPECT_NE(k.key.name, "fuzzy.footprint");
  scenario.options.method = ClosedLoopMethod::smc_pd;
  for (const auto& k : ikTunableParametersOf(scenario)) EXPECT_EQ(k.key.name.rfind("smc.", 0), 0u) << k.key.name;
  // Every method has a key to tune.
  for (const std::string& method : closedLoopMethodNames()) {
    scenario.options.method = closedLoopMethodFromString(method);
    EXPECT_FALSE(ikTunableParametersOf(scenario).empty()) << method;
  }
}

TEST(IkTuning, TheShippedIkSpecsParseAndStartFromTable31) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(ARMLAB_TUNING_DIR)) {
    if (entry.path().extension() != ".json") continue;
    std::ifstream in(entry.path());
    std::stringstream text;
    text << in.rdbuf();
    if (!isIkTuneSpec(text.str())) continue;
    ++count;
    IkTuneSpec spec;
    ASSERT_NO_THROW(spec = loadIkTuneSpec(entry.path().string())) << entry.path();
    for (std::size_t p = 0; p < spec.parameters.size(); ++p) {
      if (spec.parameters[p].name.rfind("fuzzy.membership.", 0) == 0) {
        EXPECT_EQ(spec.parameters[p].start, 0.5) << entry.path();
      }
    }
  }
  EXPECT_GE(count, 1);
}

}  // namespace
