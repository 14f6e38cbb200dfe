// Planar chain pose of the thesis's 2-link arm drawn in the scene's x–z plane (issue 3, item 3).
#include <gtest/gtest.h>

#include <cmath>

#include "armlab/scenes/arm_scene.hpp"
#include "armlab/scenes/chain_pose.hpp"
#include "armlab/util/error.hpp"

using armlab::scenes::ChainPose;
using armlab::scenes::planarChainPose;

namespace {
const std::vector<double> kLengths{7.75 / 8.75, 3.0 * 9.98 / (2.0 * 8.75)};  // Table 2.2 lengths (two_link_arm.hpp)
}

TEST(PlanarChainPose, EndEffectorMatchesClosedFormForwardKinematics) {
  for (double q1 : {-2.0, 0.0, 0.7, 3.0})
    for (double q2 : {-1.5, 0.0, 0.4, 2.9}) {
      Eigen::Vector2d q(q1, q2);
      const ChainPose pose = planarChainPose(kLengths, q);
      // Thesis geometry: angles from the horizontal, the plane's y is the scene's z.
      const double x = kLengths[0] * std::cos(q1) + kLengths[1] * std::cos(q1 + q2);
      const double y = kLengths[0] * std::sin(q1) + kLengths[1] * std::sin(q1 + q2);
      EXPECT_NEAR(pose.endEffector.translation().x(), x, 1e-12);
      EXPECT_NEAR(pose.endEffector.translation().y(), 0.0, 1e-12);
      EXPECT_NEAR(pose.endEffector.translation().z(), y, 1e-12);
      ASSERT_EQ(pose.joints.size(), 2u);
      EXPECT_NEAR(pose.joints[1].pose.translation().x(), kLengths[0] * std::cos(q1), 1e-12);
      EXPECT_NEAR(pose.joints[1].pose.translation().z(), kLengths[0] * std::sin(q1), 1e-12);
    }
}

TEST(PlanarChainPose, JointAxesAreNormalToThePlaneAndPositiveAnglesTurnUpwards) {
  const ChainPose pose = planarChainPose(kLengths, Eigen::Vector2d(0.1, 0.2));
  for (const auto& joint : pose.joints) {
    EXPECT_NEAR((joint.pose.linear().col(2) - Eigen::Vector3d(0, -1, 0)).norm(), 0.0, 1e-12);
    EXPECT_EQ(joint.type, armlab::scenes::JointType::Revolute);
  }
  // A small positive q1 from the horizontal lifts the tip (+z in the scene).
  const ChainPose up = planarChainPose(kLengths, Eigen::Vector2d(0.05, 0.0));
  EXPECT_GT(up.endEffector.translation().z(), 0.0);
}

TEST(PlanarChainPose, ReachIsTheSumOfLinkLengthsWhenStretched) {
  const ChainPose pose = planarChainPose(kLengths, Eigen::Vector2d(0.3, 0.0));
  EXPECT_NEAR(armlab::scenes::chainReach(pose), kLengths[0] + kLengths[1], 1e-12);
}

TEST(PlanarChainPose, RejectsMismatchedSizes) {
  EXPECT_THROW(planarChainPose(kLengths, Eigen::Vector3d(0, 0, 0)), armlab::InputError);
  EXPECT_THROW(planarChainPose({}, Eigen::VectorXd(0)), armlab::InputError);
}

TEST(ArmSceneTrail, KeepsAtMostItsCapacity) {
  armlab::scenes::ArmScene scene(100);
  for (int i = 0; i < 1000; ++i) scene.appendTrailPoint(Eigen::Vector3d(i * 1e-3, 0, 0));
  EXPECT_LE(scene.trailSize(), 100);
  EXPECT_GE(scene.trailSize(), 75);
  scene.clearTrail();
  EXPECT_EQ(scene.trailSize(), 0);
}

// DH chains from the kinematics module (issue 4) drawn by the same scene: the drawn end effector is the chain's
// forward kinematics, and the SCARA's third joint is prismatic.
#include "armlab/kinematics/models.hpp"
#include "armlab/scenes/robot_pose.hpp"

TEST(ChainPoseFromFrames, EndEffectorIsTheChainsForwardKinematicsAndJointTypesFollowTheTable) {
  for (const std::string& name : armlab::kinematicModelNames()) {
    const armlab::KinematicChain chain = armlab::makeKinematicModel(name);
    Eigen::VectorXd q = 0.5 * (chain.lowerLimits() + chain.upperLimits()) + 0.1 * Eigen::VectorXd::Ones(chain.dof());
    const ChainPose pose = armlab::scenes::chainPose(chain, q);
    ASSERT_EQ(static_cast<int>(pose.joints.size()), chain.dof()) << name;
    const Eigen::Isometry3d expected = armlab::forwardKinematics(chain, q);
    EXPECT_LT((pose.endEffector.translation() - expected.translation()).norm(), 1e-12) << name;
    for (int i = 0; i < chain.dof(); ++i)
      EXPECT_EQ(pose.joints[static_cast<std::size_t>(i)].type == armlab::scenes::JointType::Prismatic,
                chain.joint(i).type == armlab::JointType::prismatic)
          << name << " joint " << i + 1;
  }
}
