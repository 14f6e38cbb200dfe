// Scenario JSON: round trips, and every kind of bad input rejected with a message naming the key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "armlab/scenario/presets.hpp"
#include "armlab/scenario/scenario.hpp"
#include "armlab/util/error.hpp"
#include "support.hpp"

namespace armlab {
namespace {

std::string errorOf(const std::string& json) { return testing::scenarioErrorOf(json); }

TEST(Scenario, RoundTripsThroughJson) {
  for (const auto& name : presetNames()) {
    const Scenario a = loadPreset(name);
    const std::string text = serializeScenario(a);
    const Scenario b = parseScenario(text);
    EXPECT_EQ(serializeScenario(b), text) << name;
  }
}

TEST(Scenario, SameScenarioSameNumbers) {
  const Scenario scenario = loadPreset("s4_6_2_noise");
  const RunResult a = runScenario(scenario, 0), b = runScenario(parseScenario(serializeScenario(scenario)), 0);
  ASSERT_EQ(a.recording.rowCount(), b.recording.rowCount());
  for (int c = 0; c < a.recording.columnCount(); ++c)
    EXPECT_EQ(a.recording.column(c).values, b.recording.column(c).values) << a.recording.column(c).name;
}

TEST(Scenario, DefaultsAreTheWorkbenchOpeningScenario) {
  const Scenario s = parseScenario("{}");
  EXPECT_EQ(s.robot.kind, "two_link");
  EXPECT_EQ(s.controllers.size(), 1u);
  EXPECT_EQ(s.controllers[0].kind, "ctc");
  EXPECT_EQ(s.trajectory.kind, "thesis_4_103");
  EXPECT_EQ(s.simulation.step, 1e-3);
}

TEST(Scenario, MalformedJsonIsReported) {
  EXPECT_NE(errorOf("{\"name\": ").find("malformed JSON"), std::string::npos);
  EXPECT_NE(errorOf("[1, 2]").find("must be an object"), std::string::npos);
  EXPECT_NE(errorOf("{\"simulation\": {\"step\": NaN}}").find("malformed JSON"), std::string::npos);
}

TEST(Scenario, UnknownKeysAreNamed) {
  EXPECT_NE(errorOf(R"({"robto": {}})").find("\"robto\""), std::string::npos);
  EXPECT_NE(errorOf(R"({"simulation": {"stpe": 0.001}})").find("simulation.stpe"), std::string::npos);
  EXPECT_NE(errorOf(R"({"perturbations": {"noise": {"pos": 1}}})").find("perturbations.noise.pos"),
            std::string::npos);
}

TEST(Scenario, UnknownControllerAndParameterAreNamed) {
  EXPECT_NE(errorOf(R"({"controller": {"kind": "lqr"}})").find("unknown controller \"lqr\""), std::string::npos);
  const std::string unknownGain = errorOf(R"({"controller": {"kind": "ctc", "parameters": {"kq": 1}}})");
  EXPECT_NE(unknownGain.find("controller.parameters.kq"), std::string::npos) << unknownGain;
}

TEST(Scenario, NegativeGainNamesTheParameterAndItsRange) {
  const std::string message = errorOf(R"({"controller": {"kind": "ctc", "parameters": {"kp": [25, -1]}}})");
  EXPECT_NE(message.find("kp2"), std::string::npos) << message;
  EXPECT_NE(message.find("range"), std::string::npos) << message;
}

TEST(Scenario, StepAndDurationMustBePositive) {
  EXPECT_NE(errorOf(R"({"simulation": {"step": 0}})").find("simulation.step"), std::string::npos);
  EXPECT_NE(errorOf(R"({"simulation": {"step": -0.001}})").find("simulation.step"), std::string::npos);
  EXPECT_NE(errorOf(R"({"simulation": {"duration": 0}})").find("simulation.duration"), std::string::npos);
}

TEST(Scenario, BadValuesElsewhereAreNamed) {
  EXPECT_NE(errorOf(R"({"trajectory": {"kind": "circle"}})").find("trajectory.kind"), std::string::npos);
  EXPECT_NE(errorOf(R"J({"trajectory": {"kind": "expression", "expressions": ["sin(t)", "cos("]}})J").find("joint 2"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"trajectory": {"kind": "setpoint", "position": [1, 2, 3]}})").find("joints"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"perturbations": {"mass_percent": -150}})").find("mass_percent"), std::string::npos);
  EXPECT_NE(errorOf(R"({"perturbations": {"link_mass_percent": [0, 10]}})").find("physical"), std::string::npos);
  EXPECT_NE(errorOf(R"({"robot": {"parameters": {"beta": -3}}})").find("robot.parameters.beta"), std::string::npos);
  EXPECT_NE(errorOf(R"({"seed": -4})").find("seed"), std::string::npos);
  EXPECT_NE(errorOf(R"({"controller": {}, "controllers": []})").find("not both"), std::string::npos);
}

TEST(Scenario, PhysicalParametersAndPerLinkMass) {
  const Scenario s = parseScenario(
      R"({"robot": {"parameter_form": "physical", "parameters": {"m2": 12}},
          "perturbations": {"link_mass_percent": [0, 10]}})");
  const SimulationSetup setup = buildSimulation(s);
  EXPECT_EQ(setup.plant->dof(), 2);
}

TEST(Scenario, GeneralSerialChainsRunWithJointSines) {
  const Scenario s = parseScenario(R"({"robot": {"kind": "puma560"}, "trajectory": {"kind": "sines", "amplitude": 0.1},
                                       "simulation": {"duration": 0.5}})");
  const RunResult run = runScenario(s);
  EXPECT_EQ(run.status, SimulationStatus::Finished) << run.message;
  EXPECT_EQ(run.recording.dof(), 6);
  EXPECT_NE(errorOf(R"({"robot": {"kind": "scara", "parameters": {"alpha": 1}}})").find("two_link robot only"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"robot": {"kind": "scara"}})").find("trajectory has 2 joints"), std::string::npos);
  EXPECT_NE(errorOf(R"({"robot": {"kind": "scara"}, "trajectory": {"kind": "sines", "phase": [1, 2]}})")
                .find("trajectory.phase"),
            std::string::npos);
}

TEST(Scenario, SaveIsAtomicAndLoadsBack) {
  const auto folder = std::filesystem::temp_directory_path() / "armlab_scenario_test";
  std::filesystem::create_directories(folder);
  const std::string path = (folder / "s.json").string();
  saveScenario(loadPreset("s5_5_from_rest"), path);
  EXPECT_EQ(serializeScenario(loadScenario(path)), serializeScenario(loadPreset("s5_5_from_rest")));
  EXPECT_THROW(saveScenario(loadPreset("default"), (folder / "missing" / "s.json").string()), std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(folder / "missing"));
  EXPECT_THROW(loadScenario((folder / "nope.json").string()), InputError);
  std::filesystem::remove_all(folder);
}

TEST(Scenario, UnknownPresetListsTheKnownOnes) {
  try {
    loadPreset("nope");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("default"), std::string::npos);
  }
}

}  // namespace
}  // namespace armlab
