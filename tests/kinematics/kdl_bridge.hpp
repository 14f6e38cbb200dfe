#pragma once
// Builds an Orocos KDL chain from an ArmLab DH table, for independent cross-checks in tests and benchmarks.
// KDL is never linked into core (common brief).
#include <kdl/chain.hpp>
#include <kdl/frames.hpp>

#include "armlab/kinematics/kinematic_chain.hpp"

namespace armlab {

/// Segment i = Joint(RotZ or TransZ) followed by KDL's standard DH frame Rz(θ0) Tz(d0) Tx(a) Rx(α).
inline KDL::Chain toKdlChain(const KinematicChain& chain) {
  KDL::Chain kdlChain;
  for (const DhJoint& joint : chain.joints()) {
    const KDL::Joint kdlJoint(joint.type == JointType::revolute ? KDL::Joint::RotZ : KDL::Joint::TransZ);
    kdlChain.addSegment(
        KDL::Segment(kdlJoint, KDL::Frame::DH(joint.a, joint.alpha, joint.dOffset, joint.thetaOffset)));
  }
  return kdlChain;
}

inline Eigen::Isometry3d toEigen(const KDL::Frame& frame) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) pose.linear()(r, c) = frame.M(r, c);
    pose.translation()[r] = frame.p[r];
  }
  return pose;
}

inline KDL::Frame toKdl(const Eigen::Isometry3d& pose) {
  const Eigen::Matrix3d& r = pose.linear();
  return KDL::Frame(KDL::Rotation(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2)),
                    KDL::Vector(pose.translation().x(), pose.translation().y(), pose.translation().z()));
}

}  // namespace armlab
