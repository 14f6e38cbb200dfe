// Robot-aware defaults (issue 11, item 2): a scenario moved to any robot runs with every controller, and units follow
// the joint type. Today's main fails the first test: "trajectory has 2 joints but the robot has 6".
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <utility>

#include <cmath>

#include "armlab/control/registry.hpp"
#include "armlab/model/robot_library.hpp"
#include "armlab/scenario/robot_defaults.hpp"
#include "armlab/util/error.hpp"

namespace armlab {
namespace {

Scenario opening(const std::string& controller) {
  Scenario base;  // the workbench's opening scenario: 2-link arm, (4.103)
  base.controllers[0].kind = controller;
  base.controllers[0].parameters["kp"] = {40, 40};  // a 2-link tuning that must not reach another robot
  base.simulation.duration = 2.0;
  base.metrics.settlingTime = 1.0;
  return base;
}

// Every controller on every robot, from the opening scenario moved to the robot: it runs 2 s without diverging, and
// the strong trackers (CTC, SMC with boundary layer, hybrid) hold every joint within 1e-3 after the first second.
// The adaptive PD-SMC runs on every robot too (the general chain's regressor, docs/serial_chains.md).
// The shipped URDF robots (puma560_urdf, ur5e, panda_like, scara_urdf) take their defaults from a closed-loop
// bandwidth on joint sines off the middle of the limits (urdfJointSines): with the 2-link gains scaled by M_jj / M_ref
// the adaptive law diverged on the UR5e, and on the Panda-like arm PID, adaptive PD-SMC and HJI diverged at the
// middle pose (q2 = 0 aligns joints 1 and 3). The PUMA file's per-joint laws without the model (PID, P-SMC, HJI,
// RBF) diverged within 3 ms at 1 kHz while the file had no rotors (a wrist of 4e-5 kg·m² against 0.22 N·m·s of motor
// friction referred to the joint: stiffer than RK4 at 1 ms); with the rotor inertias on its transmissions they run.
// The boundary-layer SMC holds the URDF arms within 1e-2 (its band is φ / c of the bandwidth-sized slope), the
// exact-model laws within 1e-3.
TEST(RobotDefaults, EveryControllerRunsOnEveryRobot) {
  const std::vector<std::string> urdfRobots = shippedUrdfRobotNames();
  for (const RobotInfo& robot : robotKinds())
    for (const ControllerInfo& controller : controllerKinds()) {
      std::vector<std::string> dropped;
      const Scenario moved = scenarioForRobot(opening(controller.kind), robot.kind, &dropped);
      ASSERT_TRUE(dropped.empty()) << robot.kind << " " << controller.kind << ": " << dropped.front();
      const RunResult result = runScenario(moved, 0);
      EXPECT_EQ(result.status, SimulationStatus::Finished) << robot.kind << " " << controller.kind << ": " << result.message;
      if (controller.kind != "ctc" && controller.kind != "smc_sat" && controller.kind != "hybrid") continue;
      const bool urdf = std::find(urdfRobots.begin(), urdfRobots.end(), robot.kind) != urdfRobots.end();
      const double bound = urdf && controller.kind == "smc_sat" ? 1e-2 : 1e-3;
      for (std::size_t j = 0; j < result.metrics.joints.size(); ++j)
        EXPECT_LT(result.metrics.joints[j].maxErrorAfterSettling, bound)
            << robot.kind << " " << controller.kind << " joint " << j + 1;
    }
}

// Without the inertia scaling the 2-link arm's PID and hybrid gains diverge on the SCARA's light wrist at 1 ms
// (chain_scara_ctc's note); with it they run.
TEST(RobotDefaults, GainsScaledToTheJointInertiasKeepTheScaraStable) {
  for (const char* kind : {"pid", "hybrid"}) {
    Scenario scaled = scenarioForRobot(opening(kind), "scara");
    Scenario unscaled = scaled;
    unscaled.controllers[0].parameters.clear();
    EXPECT_EQ(runScenario(scaled, 0).status, SimulationStatus::Finished) << kind;
    EXPECT_EQ(runScenario(unscaled, 0).status, SimulationStatus::Diverged) << kind;
  }
}

TEST(RobotDefaults, PumaGetsJointSinesStartingAtRestOnTheTrajectoryAndScaledGains) {
  Scenario base;
  base.controllers[0].kind = "pid";
  base.initialCondition.kind = "rest";
  const Scenario puma = scenarioForRobot(base, "puma560");
  EXPECT_EQ(puma.trajectory.kind, "sines");
  ASSERT_EQ(puma.trajectory.amplitude.size(), 6u);
  ASSERT_EQ(puma.initialCondition.position.size(), 6u);
  for (std::size_t j = 0; j < 6; ++j) EXPECT_DOUBLE_EQ(puma.initialCondition.position[j], puma.trajectory.offset[j]);
  // kp in N·m/rad: the PUMA's wrist (q6, ~0.2 kg·m² with its drive) gets far less than its shoulder.
  const std::vector<double>& kp = puma.controllers[0].parameters.at("kp");
  ASSERT_EQ(kp.size(), 6u);
  EXPECT_LT(kp[5], kp[0] / 5);
  // Back to the 2-link arm: the thesis trajectory and the defaults themselves.
  const Scenario back = scenarioForRobot(puma, "two_link");
  EXPECT_EQ(back.trajectory.kind, "thesis_4_103");
  EXPECT_TRUE(back.controllers[0].parameters.empty());
  EXPECT_EQ(back.initialCondition.position.size(), 2u);
}

TEST(RobotDefaults, UnitsFollowTheJointType) {
  const std::vector<JointType> scara = jointTypes(*makeDynamicRobot("scara"));
  ASSERT_EQ(scara.size(), 4u);
  EXPECT_EQ(scara[2], JointType::prismatic);
  EXPECT_EQ(scara[0], JointType::revolute);
  EXPECT_EQ(jointUnits(JointType::prismatic).effort, "N");
  EXPECT_EQ(jointUnits(JointType::revolute).velocity, "rad/s");
  EXPECT_EQ(unitForJoint("N·m/rad", JointType::prismatic), "N/m");
  EXPECT_EQ(unitForJoint("N·m·s/rad", JointType::prismatic), "N·s/m");
  EXPECT_EQ(unitForJoint("N·m/(rad·s)", JointType::prismatic), "N/(m·s)");
  EXPECT_EQ(unitForJoint("1/s²", JointType::prismatic), "1/s²");
  EXPECT_EQ(unitForJoint("N·m/rad", JointType::revolute), "N·m/rad");
  EXPECT_THROW(scenarioForRobot(Scenario{}, "no_such_robot"), InputError);
  // The recording (CSV, MAT) too: the SCARA's d3 in m, m/s, N; θ2 in rad.
  Scenario run = scenarioForRobot(Scenario{}, "scara");
  run.simulation.duration = 0.01;
  const Recording recording = runScenario(run, 0).recording;
  EXPECT_EQ(recording.column(recording.positionColumn(2)).unit, "m");
  EXPECT_EQ(recording.column(recording.errorRateColumn(2)).unit, "m/s");
  EXPECT_EQ(recording.column(recording.torqueColumn(2)).unit, "N");
  EXPECT_EQ(recording.column(recording.positionColumn(1)).unit, "rad");
  EXPECT_EQ(recording.column(recording.torqueColumn(1)).unit, "N·m");
}

}  // namespace
}  // namespace armlab
