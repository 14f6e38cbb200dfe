// File → Open robot (URDF) (app/gui/urdf_robot.*): the scenario moves onto the file's chain with sines about the
// middle of its limits and gains sized to it, and runs; a broken file is refused with the importer's message and
// leaves nothing half-changed (the function returns a new scenario or throws).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "armlab/model/robot_library.hpp"
#include "armlab/scenario/presets.hpp"
#include "armlab/util/error.hpp"
#include "urdf_robot.hpp"

namespace armlab {
namespace {

TEST(OpenUrdfRobot, CurrentScenarioMovesOntoTheFilesChainAndRuns) {
  const auto path = std::filesystem::temp_directory_path() / "armlab_open_robot_panda.urdf";
  std::ofstream(path) << shippedUrdfRobot("panda_like");
  Scenario current = loadPreset("s4_14_from_rest");  // 2-link gains, staged disturbance, thesis trajectory
  current.simulation.duration = 0.5;
  const Scenario moved = gui::scenarioWithUrdfRobot(current, path.string());
  EXPECT_EQ(moved.robot.kind, "urdf");
  EXPECT_EQ(moved.trajectory.kind, "sines");
  ASSERT_EQ(moved.trajectory.offset.size(), 7u);
  EXPECT_NEAR(moved.trajectory.offset[3], 0.5 * (-3.0718 - 0.0698) + 0.5, 1e-12);  // joint 4's range is all negative
  EXPECT_NEAR(moved.trajectory.offset[1], 0.5, 1e-12);  // off q2 = 0, where joints 1 and 3 line up
  EXPECT_EQ(moved.controllers.size(), current.controllers.size());
  for (const ControllerSpec& controller : moved.controllers) {
    EXPECT_TRUE(controller.parameters.empty()) << controller.kind;
    EXPECT_EQ(controller.tuningBandwidth, 10.0) << controller.kind;
  }
  for (int i = 0; i < static_cast<int>(moved.controllers.size()); ++i)
    EXPECT_EQ(runScenario(moved, i).status, SimulationStatus::Finished) << moved.controllers[static_cast<std::size_t>(i)].kind;
  std::filesystem::remove(path);
  try {
    gui::scenarioWithUrdfRobot(current, std::string(ARMLAB_URDF_CORPUS_DIR) + "/floating_joint.urdf");
    ADD_FAILURE();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("joint 'free' is floating"), std::string::npos);
  }
}

}  // namespace
}  // namespace armlab
