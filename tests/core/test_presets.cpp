// Every preset parses, runs every one of its controllers to the end, and keeps the error within a turn (bounded;
// whether a controller tracks well is what the preset measures, not a pass criterion).
#include <gtest/gtest.h>

#include <cmath>

#include "armlab/scenario/presets.hpp"
#include "support.hpp"

namespace armlab {
namespace {

class PresetRun : public ::testing::TestWithParam<std::string> {};

TEST_P(PresetRun, EveryControllerFinishesBounded) {
  const Scenario scenario = loadPreset(GetParam());
  for (std::size_t i = 0; i < scenario.controllers.size(); ++i) {
    const RunResult run = runScenario(scenario, static_cast<int>(i));
    EXPECT_EQ(run.status, SimulationStatus::Finished) << run.label << ": " << run.message;
    for (int j = 0; j < run.recording.dof(); ++j)
      EXPECT_LT(testing::maxAbsColumn(run.recording, run.recording.errorColumn(j)), 2.0 * M_PI)
          << run.label << " joint " << j + 1;
  }
}

INSTANTIATE_TEST_SUITE_P(AllPresets, PresetRun, ::testing::ValuesIn(presetNames()),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace armlab
