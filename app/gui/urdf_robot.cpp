#include "urdf_robot.hpp"

#include <algorithm>
#include <filesystem>

#include "armlab/model/urdf_import.hpp"
#include "armlab/scenario/robot_defaults.hpp"

namespace armlab::gui {

Scenario scenarioWithUrdfRobot(const Scenario& current, const std::string& path) {
  const UrdfRobot robot = importUrdfFile(path);  // checks the file before the scenario changes
  Scenario s = current;
  s.name = "URDF " + robot.dynamics.name();
  s.robot = RobotSpec{};
  s.robot.kind = "urdf";
  s.robot.file = std::filesystem::absolute(path).lexically_normal().string();
  s.robot.gravity = current.robot.gravity;
  s.trajectory = urdfJointSines(robot.dynamics);
  s.initialCondition = InitialConditionSpec{};
  s.initialCondition.kind = "trajectory";
  // Gains chosen for another robot do not carry over: keep the laws, size their gains to this one.
  for (ControllerSpec& controller : s.controllers) {
    controller.parameters.clear();
    if (controller.tuningBandwidth <= 0.0) controller.tuningBandwidth = kUrdfDefaultBandwidth;
  }
  s.perturbations.disturbance = DisturbanceSpec{};  // staged and expression disturbances are per joint
  s.perturbations.uncertainty.linkMassPercent.clear();
  return s;
}

}  // namespace armlab::gui
