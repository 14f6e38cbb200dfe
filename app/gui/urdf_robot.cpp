#include "urdf_robot.hpp"

#include <algorithm>
#include <filesystem>

#include "armlab/model/urdf_import.hpp"

namespace armlab::gui {

Scenario scenarioWithUrdfRobot(const Scenario& current, const std::string& path) {
  const UrdfRobot robot = importUrdfFile(path);  // checks the file before the scenario changes
  Scenario s = current;
  s.name = "URDF " + robot.dynamics.name();
  s.robot = RobotSpec{};
  s.robot.kind = "urdf";
  s.robot.file = std::filesystem::absolute(path).lexically_normal().string();
  s.robot.gravity = current.robot.gravity;
  s.trajectory = TrajectorySpec{};
  s.trajectory.kind = "sines";
  for (int j = 0; j < robot.dynamics.dof(); ++j) {
    const DhJoint& joint = robot.dynamics.chain().joint(j);
    const double middle = 0.5 * (joint.lowerLimit + joint.upperLimit);
    // Revolute joints half a radian off the middle: the middle is often a singular pose (the Panda's q2 = 0 lines
    // up joints 1 and 3 and leaves M a nearly massless mode that per-joint torque gains drive unstable at 1 kHz).
    const double low = joint.lowerLimit + 0.25, high = std::max(low, joint.upperLimit - 0.25);
    const double offset = joint.type == JointType::revolute ? std::clamp(middle + 0.5, low, high) : middle;
    s.trajectory.offset.push_back(offset);
  }
  s.trajectory.amplitude = {0.2};
  s.initialCondition = InitialConditionSpec{};
  s.initialCondition.kind = "trajectory";
  // Gains chosen for another robot do not carry over: keep the laws, size their gains to this one.
  for (ControllerSpec& controller : s.controllers) {
    controller.parameters.clear();
    if (controller.tuningBandwidth <= 0.0) controller.tuningBandwidth = 10.0;
  }
  s.perturbations.disturbance = DisturbanceSpec{};  // staged and expression disturbances are per joint
  s.perturbations.uncertainty.linkMassPercent.clear();
  return s;
}

}  // namespace armlab::gui
