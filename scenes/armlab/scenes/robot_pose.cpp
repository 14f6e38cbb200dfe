#include "armlab/scenes/robot_pose.hpp"

#include "armlab/model/serial_chain_dynamics.hpp"
#include "armlab/util/error.hpp"

namespace armlab::scenes {

bool canDraw(const DynamicsModel& model) {
  if (dynamic_cast<const SerialChainDynamics*>(&model) != nullptr) return true;
  return static_cast<int>(model.linkLengths().size()) == model.dof() && model.dof() > 0;
}

ChainPose robotPose(const DynamicsModel& model, ConstVectorRef q) {
  require(canDraw(model), "scene: the robot '" + model.name() + "' has no link geometry to draw");
  // A planar chain keeps the thesis's drawing (its plane is the scene's x–z); any other chain (the SCARA, the
  // PUMA, an imported URDF) is drawn from its DH frames, z up.
  if (static_cast<int>(model.linkLengths().size()) == model.dof()) return planarChainPose(model.linkLengths(), q);
  return chainPose(dynamic_cast<const SerialChainDynamics&>(model).chain(), q);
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
