#pragma once
// A SerialChainDynamics as an Orocos KDL chain, for the cross-check tests and the benchmark (never in core).
// Each DH row becomes a segment: joint RotZ (revolute) or TransZ (prismatic) at the segment root, tip frame
// KDL::Frame::DH(a, α, d, θ) (the same A_i of (3.12) once the joint has moved by q along z), and the link inertia,
// which KDL expresses in the segment's tip frame, i.e. our DH frame i: no change of frame is needed. The armature
// is KDL's joint inertia. KDL knows no Coulomb or viscous friction.
#include <kdl/chain.hpp>

#include "armlab/model/serial_chain_dynamics.hpp"

namespace armlab::testing {

inline KDL::Chain toKdlChain(const SerialChainDynamics& model) {
  KDL::Chain chain;
  const auto& p = model.parameters();
  for (int i = 0; i < model.dof(); ++i) {
    const DhJoint& joint = model.chain().joint(i);
    const LinkInertia& link = p.links[static_cast<std::size_t>(i)];
    const double armature = p.armature.size() ? p.armature[i] : 0.0;
    const KDL::Joint kdlJoint(joint.type == JointType::revolute ? KDL::Joint::RotZ : KDL::Joint::TransZ, 1.0, 0.0,
                              armature);
    const Eigen::Matrix3d& I = link.inertia;
    const KDL::RigidBodyInertia inertia(
        link.mass, KDL::Vector(link.centreOfMass.x(), link.centreOfMass.y(), link.centreOfMass.z()),
        KDL::RotationalInertia(I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)));
    chain.addSegment(
        KDL::Segment(kdlJoint, KDL::Frame::DH(joint.a, joint.alpha, joint.dOffset, joint.thetaOffset), inertia));
  }
  return chain;
}

}  // namespace armlab::testing
