// §4.14 closed loop: the neural baselines keep the perturbed arm (+15 % mass and viscous friction, staged
// disturbance C11) on the thesis trajectory (4.103), and their weights stay bounded.
#include <gtest/gtest.h>

#include <cmath>

#include "armlab/scenario/presets.hpp"

namespace armlab {
namespace {

struct Case {
  const char* kind;
  std::map<std::string, std::vector<double>> parameters;
};

// Largest weight norm over [from, to) (s), from the recorded weight_norm internal.
double maxWeightNorm(const Recording& recording, double from, double to) {
  const int column = recording.find("weight_norm");
  EXPECT_GE(column, 0);
  const std::vector<double>& time = recording.column(Recording::kTime).values;
  double largest = 0.0;
  for (std::size_t k = 0; k < time.size(); ++k) {
    if (time[k] < from || time[k] >= to) continue;
    const double v = recording.column(column).values[k];
    largest = std::max(largest, std::isfinite(v) ? v : INFINITY);
  }
  return largest;
}

TEST(NeuralClosedLoop, BoundedOnTheThesisTrajectoryUnderSection414Perturbations) {
  const std::vector<Case> cases = {
      {"hji_nn", {}},
      {"hji_nn", {{"weight_law", {1.0}}}},
      {"rbf_ctc", {}},
  };
  for (const char* preset : {"s4_14_on_trajectory", "s4_14_from_rest"}) {
    Scenario scenario = loadPreset(preset);
    scenario.controllers.clear();
    for (const Case& c : cases) {
      ControllerSpec spec;
      spec.kind = c.kind;
      spec.parameters = c.parameters;
      scenario.controllers.push_back(spec);
    }
    for (int i = 0; i < static_cast<int>(cases.size()); ++i) {
      const std::string name = std::string(preset) + " " + cases[i].kind + (cases[i].parameters.empty() ? "" : " L");
      const RunResult result = runScenario(scenario, i);
      ASSERT_EQ(result.status, SimulationStatus::Finished) << name << ": " << result.message;
      // Bounded tracking: after the first second the error stays well inside the workspace (the trajectory's
      // own amplitude is about 0.6 rad); a loss of stability shows as errors of order 1 rad or divergence.
      for (const JointMetrics& joint : result.metrics.joints) EXPECT_LT(joint.maxErrorAfterSettling, 0.5) << name;
      // Bounded weights that do not drift: the second half of the run adds no growth beyond the first half's.
      const double firstHalf = maxWeightNorm(result.recording, 0.0, 5.0);
      const double secondHalf = maxWeightNorm(result.recording, 5.0, 1e9);
      EXPECT_LT(secondHalf, 1e4) << name;
      EXPECT_LE(secondHalf, 1.5 * firstHalf + 1e-12) << name;
      if (cases[i].parameters.empty() && std::string(cases[i].kind) == "hji_nn") {
        EXPECT_EQ(firstHalf + secondHalf, 0.0) << name;  // C9: the printed law keeps W = 0
      }
    }
  }
}

}  // namespace
}  // namespace armlab
