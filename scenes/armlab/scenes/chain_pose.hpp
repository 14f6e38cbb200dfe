#pragma once
// The pose of a serial chain as the scene draws it: one frame per joint (the joint axis is the frame's local z),
// the end-effector frame, and each joint's type. Any kinematics (the planar 2-link arm here, DH chains from the
// kinematics module) can produce it, so the scene never needs to know the robot.
#include <Eigen/Geometry>
#include <vector>

#include "armlab/util/types.hpp"

namespace armlab::scenes {

enum class JointType { Revolute, Prismatic };

struct JointFrame {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< X_WJ: joint frame in the scene world (z up, m)
  JointType type = JointType::Revolute;
};

struct ChainPose {
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();         ///< X_WB
  std::vector<JointFrame> joints;                                 ///< base to tip
  Eigen::Isometry3d endEffector = Eigen::Isometry3d::Identity();  ///< X_WE
};

/// The thesis's planar 2-link arm (2.30) drawn in the scene's vertical x–z plane: the thesis measures q from the
/// horizontal x axis with gravity along −y, so the thesis's (x, y) maps to the scene's (x, z) and every joint axis
/// is the scene's −y. `linkLengths` has 2 entries (m), `q` 2 (rad). Throws InputError on other sizes.
ChainPose planarChainPose(const std::vector<double>& linkLengths, ConstVectorRef q);

/// End-effector position of the planar chain in the scene world (m): (Σ l_i cos Σq, 0, Σ l_i sin Σq).
Eigen::Vector3d planarEndEffectorPosition(const std::vector<double>& linkLengths, ConstVectorRef q);

/// Farthest any point of the chain can be from the base (m), for framing a camera.
double chainReach(const ChainPose& pose);

}  // namespace armlab::scenes
