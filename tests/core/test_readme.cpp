// The README's scenario example is a scenario that runs (issue 11: it was rejected, link_mass_percent with
// parameter_form lumped, exit 2).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "armlab/scenario/scenario.hpp"

namespace armlab {
namespace {

TEST(Readme, ScenarioExampleParsesAndRuns) {
  std::ifstream in(ARMLAB_README_PATH);
  ASSERT_TRUE(in) << ARMLAB_README_PATH;
  std::stringstream text;
  text << in.rdbuf();
  const std::string readme = text.str();
  const std::size_t section = readme.find("## Scenario files");
  ASSERT_NE(section, std::string::npos);
  const std::size_t open = readme.find("```json\n", section);
  ASSERT_NE(open, std::string::npos);
  const std::size_t close = readme.find("```", open + 8);
  ASSERT_NE(close, std::string::npos);
  Scenario example;
  ASSERT_NO_THROW(example = parseScenario(readme.substr(open + 8, close - open - 8)));
  EXPECT_EQ(example.robot.parameterForm, "physical");
  EXPECT_EQ(example.perturbations.uncertainty.linkMassPercent.size(), 2u);
  example.simulation.duration = 2.0;  // a few seconds are enough to see it run
  EXPECT_EQ(runScenario(example, 0).status, SimulationStatus::Finished);
}

}  // namespace
}  // namespace armlab
