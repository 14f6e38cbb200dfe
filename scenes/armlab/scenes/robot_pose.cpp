#include "armlab/scenes/robot_pose.hpp"

#include "armlab/model/serial_chain_dynamics.hpp"
#include "armlab/util/error.hpp"

namespace armlab::scenes {

bool canDraw(const DynamicsModel& model) {
  if (dynamic_cast<const SerialChainDynamics*>(&model)) return true;
  return static_cast<int>(model.linkLengths().size()) == model.dof() && model.dof() > 0;
}

ChainPose robotPose(const DynamicsModel& model, ConstVectorRef q) {
  require(canDraw(model), "scene: the robot '" + model.name() + "' has no link geometry to draw");
  // The 2-link arm (2.30) in the scene's x–z plane from its link lengths; a serial chain (SCARA, PUMA) from its DH
  // frames. (planar_2link_chain has both; its planar pose keeps the 2-link arm's look.)
  if (static_cast<int>(model.linkLengths().size()) == model.dof()) return planarChainPose(model.linkLengths(), q);
  return chainPose(static_cast<const SerialChainDynamics&>(model).chain(), q);
}

ChainPose chainPoseFromFrames(const std::vector<armlab::JointFrame>& frames) {
  require(frames.size() >= 2, "scene: a chain needs a base frame and at least one joint");
  ChainPose pose;
  pose.base = frames.front().pose;
  for (std::size_t i = 0; i + 1 < frames.size(); ++i) {
    JointFrame joint;
    joint.pose = frames[i].pose;
    joint.type = frames[i].nextJointType == armlab::JointType::prismatic ? JointType::Prismatic : JointType::Revolute;
    pose.joints.push_back(joint);
  }
  pose.endEffector = frames.back().pose;
  return pose;
}

ChainPose chainPose(const KinematicChain& chain, ConstVectorRef q) { return chainPoseFromFrames(jointFrames(chain, q)); }

}  // namespace armlab::scenes
