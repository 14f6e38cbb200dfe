#pragma once
// Chain poses of a dynamics model for drawing. The 2-link dynamic arm is planar: its frames come from
// linkLengths() (planarChainPose) until the kinematics module's DH chains are wired in.
#include "armlab/kinematics/kinematic_chain.hpp"
#include "armlab/model/dynamics_model.hpp"
#include "armlab/scenes/chain_pose.hpp"

namespace armlab::scenes {

/// True when `model` has geometry the scene can draw.
bool canDraw(const DynamicsModel& model);
/// The pose of `model` at joint positions `q` (dof()); throws InputError naming the model if it has no geometry.
ChainPose robotPose(const DynamicsModel& model, ConstVectorRef q);

/// The pose of a DH chain from the kinematics module's frames 0..n (jointFrames()): joint i+1 turns or slides
/// about frame i's z axis, and frame n is the end effector.
ChainPose chainPoseFromFrames(const std::vector<armlab::JointFrame>& frames);
/// chainPoseFromFrames(jointFrames(chain, q)).
ChainPose chainPose(const KinematicChain& chain, ConstVectorRef q);

}  // namespace armlab::scenes
