// Tuning a closed-loop IK run (issue 15, item 4: the fuzzy membership functions and the IK constants) through the
// dynamics tuning's optimiser: a closed-form optimum found, membership tuning that improves on Table 3.1 inside its
// bounds with ordered sets, a tuned scenario that reproduces its cost, and bad specifications named.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "armlab/ik/closed_loop_ik.hpp"
#include "armlab/ik/ik_scenario.hpp"
#include "armlab/kinematics/models.hpp"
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
      if (spec.parameters[p].name.rfind("fuzzy.membership.", 0) == 0) EXPECT_EQ(spec.parameters[p].start, 0.5) << entry.path();
    }
  }
  EXPECT_GE(count, 1);
}

}  // namespace
