// IK scenarios as text (issue 14 item 4): the text the IK tab edits and saves reads back to the same scenario, every
// constant written survives the round trip, and a template run is the run of the preset it was taken from.
#include <gtest/gtest.h>

#include "armlab/ik/ik_presets.hpp"
#include "armlab/ik/ik_scenario_text.hpp"
#include "armlab/kinematics/models.hpp"
#include "armlab/util/error.hpp"

namespace armlab {
namespace {

TEST(IkScenarioText, EveryTemplateAndMethodRoundTrips) {
  for (const std::string& model : kinematicModelNames())
    for (const std::string& method : closedLoopMethodNames()) {
      const IkScenario scenario = ikScenarioTemplate(model, method);
      EXPECT_EQ(toString(scenario.options.method), method);
      // The step is the parser's for the method: the SMC-type loops' 5 µs (C6), 1 ms for the first-order ones.
      const bool stiff = method == "smc_pd" || method == "novakovic";
      EXPECT_EQ(scenario.options.step, stiff ? 5e-6 : 1e-3) << model << " " << method;
      const std::string text = serializeIkScenario(scenario);
      IkScenario back;
      ASSERT_NO_THROW(back = parseIkScenario(text)) << model << " " << method << "\n" << text;
      EXPECT_EQ(serializeIkScenario(back), text) << model << " " << method;
      EXPECT_NO_THROW(resolveIkScenario(back, makeKinematicModel(model))) << model << " " << method;
    }
}

// Every constant set away from its default is read back: the serializer writes each key the parser reads.
TEST(IkScenarioText, EveryConstantSurvivesTheRoundTrip) {
  IkScenario s = ikScenarioTemplate("scara");
  s.constants = scaraConstants356();
  s.constants->amplitude = 0.31;
  s.constants->zRate = -0.07;
  ClosedLoopOptions& o = s.options;
  o.startTime = 0.5, o.duration = 3.25, o.step = 2e-6, o.recordInterval = 2e-3, o.convergenceTolerance = 2e-4;
  o.integrator = ClosedLoopIntegrator::rosenbrock2;
  o.clikGain = 7.5, o.dlsDamping = 0.17, o.dampingMin = 0.01, o.dampingMax = 0.2, o.dampingErrorScale = 0.04;
  o.manipulabilityThreshold = 0.03;
  s.manipulabilityThresholdGiven = true;
  o.fuzzyKe = 0.25, o.fuzzyKd = 0.15, o.fuzzyKf = 27, o.footprint = 0.05, o.fuzzyMapping = FuzzyMapping::transpose;
  o.fuzzyErrorPeak = 0.4, o.fuzzyRatePeak = 0.6, o.fuzzyOutputPeak = 0.45;
  o.kp = 450, o.kd = 12, o.switchingGain = 420, o.boundaryLayer = 0.02, o.slope = 40;
  o.novakovicDelta = 8, o.denominator = NovakovicDenominator::spong, o.denominatorEpsilon = 0.02;
  o.targetNoise = 1e-3, o.jointNoise = 2e-3, o.noiseSeed = 7;
  o.initialVelocity = Vector::Constant(4, 0.1);
  s.q0 = {0.1, 1.2, 0.5, -0.2};
  const IkScenario back = parseIkScenario(serializeIkScenario(s));
  const ClosedLoopOptions& b = back.options;
  EXPECT_EQ(back.constants->amplitude, 0.31);
  EXPECT_EQ(back.constants->zRate, -0.07);
  EXPECT_EQ(back.q0, s.q0);
  EXPECT_EQ(b.startTime, 0.5);
  EXPECT_EQ(b.duration, 3.25);
  EXPECT_EQ(b.step, 2e-6);
  EXPECT_EQ(b.recordInterval, 2e-3);
  EXPECT_EQ(b.convergenceTolerance, 2e-4);
  EXPECT_EQ(b.integrator, ClosedLoopIntegrator::rosenbrock2);
  EXPECT_EQ(b.clikGain, 7.5);
  EXPECT_EQ(b.dlsDamping, 0.17);
  EXPECT_EQ(b.dampingMin, 0.01);
  EXPECT_EQ(b.dampingMax, 0.2);
  EXPECT_EQ(b.dampingErrorScale, 0.04);
  EXPECT_TRUE(back.manipulabilityThresholdGiven);
  EXPECT_EQ(b.manipulabilityThreshold, 0.03);
  EXPECT_EQ(b.fuzzyKe, 0.25);
  EXPECT_EQ(b.fuzzyKd, 0.15);
  EXPECT_EQ(b.fuzzyKf, 27);
  EXPECT_EQ(b.footprint, 0.05);
  EXPECT_EQ(b.fuzzyMapping, FuzzyMapping::transpose);
  EXPECT_EQ(b.fuzzyErrorPeak, 0.4);
  EXPECT_EQ(b.fuzzyRatePeak, 0.6);
  EXPECT_EQ(b.fuzzyOutputPeak, 0.45);
  EXPECT_EQ(b.kp, 450);
  EXPECT_EQ(b.kd, 12);
  EXPECT_EQ(b.switchingGain, 420);
  EXPECT_EQ(b.boundaryLayer, 0.02);
  EXPECT_EQ(b.slope, 40);
  EXPECT_EQ(b.novakovicDelta, 8);
  EXPECT_EQ(b.denominator, NovakovicDenominator::spong);
  EXPECT_EQ(b.denominatorEpsilon, 0.02);
  EXPECT_EQ(b.targetNoise, 1e-3);
  EXPECT_EQ(b.jointNoise, 2e-3);
  EXPECT_EQ(b.noiseSeed, 7u);
  EXPECT_EQ(b.initialVelocity, o.initialVelocity);
  // Novakovic's slope is written as its α (the parser refuses α and β together).
  s.options.method = ClosedLoopMethod::novakovic;
  EXPECT_EQ(parseIkScenario(serializeIkScenario(s)).options.slope, 40);
}

// The 2-link template is §3.2.1's PD-fuzzy run: its figures equal the preset's fuzzy_pd figures bit for bit.
TEST(IkScenarioText, TheTwoLinkTemplateRunIsThePresetsFuzzyRun) {
  const IkPresetResult preset = runIkPreset("two_link_fuzzy_vs_dls");
  const IkPresetResult run = runIkScenario(parseIkScenario(serializeIkScenario(ikScenarioTemplate("planar_2link"))));
  ASSERT_EQ(run.runs.size(), 1u);
  EXPECT_EQ(run.runs.front().label, "fuzzy_pd");
  int compared = 0;
  for (const auto& [key, value] : run.figures)
    for (const auto& [presetKey, presetValue] : preset.figures)
      if (key == presetKey) {
        EXPECT_EQ(value, presetValue) << key;
        ++compared;
      }
  EXPECT_GE(compared, 8);
  EXPECT_THROW(ikScenarioTemplate("nosuch"), InputError);
}

}  // namespace
}  // namespace armlab
