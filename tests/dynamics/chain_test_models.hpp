#pragma once
// Models shared by the serial-chain tests: the named robots of robot_library.hpp plus a chain with mixed joint types,
// DH offsets on every row, full inertia tensors and armature, so that no simplification of the named robots (zero
// products of inertia, α ∈ {0, ±π/2}) can hide an error.
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "armlab/kinematics/kinematic_chain.hpp"
#include "armlab/model/robot_library.hpp"
#include "armlab/trajectory/trajectory.hpp"

namespace armlab::testing {

/// A 5-joint chain R-P-R-R-P drawn with a fixed seed: offsets, twists and inertial parameters all non-trivial.
inline SerialChainDynamics makeMixedChain(bool gravity = true) {
  std::mt19937_64 random(20261214);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const JointType types[5] = {JointType::revolute, JointType::prismatic, JointType::revolute, JointType::revolute,
                              JointType::prismatic};
  std::vector<DhJoint> joints;
  SerialChainInertialParameters parameters;
  for (int i = 0; i < 5; ++i) {
    DhJoint joint;
    joint.type = types[i];
    joint.thetaOffset = 0.8 * unit(random);
    joint.dOffset = 0.3 * unit(random);
    joint.a = 0.5 * unit(random);
    joint.alpha = 1.5 * unit(random);
    joint.lowerLimit = joint.type == JointType::revolute ? -3.0 : -0.5;
    joint.upperLimit = joint.type == JointType::revolute ? 3.0 : 0.5;
    joints.push_back(joint);
    LinkInertia link;
    link.mass = 1.0 + 2.0 * (unit(random) + 1.0);
    link.centreOfMass = Eigen::Vector3d(0.2 * unit(random), 0.2 * unit(random), 0.2 * unit(random));
    // A random rotation of a random set of principal moments that satisfy the triangle inequality.
    const Eigen::Vector3d principal(0.05 + 0.02 * unit(random), 0.06 + 0.02 * unit(random), 0.07 + 0.02 * unit(random));
    const Eigen::Matrix3d rotation =
        Eigen::Quaterniond(unit(random), unit(random), unit(random), unit(random)).normalized().toRotationMatrix();
    link.inertia = rotation * principal.asDiagonal() * rotation.transpose();
    link.inertia = 0.5 * (link.inertia + link.inertia.transpose()).eval();
    parameters.links.push_back(link);
  }
  parameters.viscous = Vector::Constant(5, 0.3);
  parameters.coulomb = Vector::Constant(5, 0.2);
  parameters.armature = (Vector(5) << 0.05, 0.1, 0.0, 0.02, 0.3).finished();
  parameters.gravity = Eigen::Vector3d(0.3, -1.1, -9.7);  // deliberately not along an axis
  return SerialChainDynamics("mixed_chain", KinematicChain("mixed_chain", joints), parameters, gravity);
}

/// Every model the property tests run on.
inline std::vector<SerialChainDynamics> allTestModels(bool gravity = true) {
  return {makePlanarTwoLinkChain(TwoLinkPhysicalParameters::thesisEquivalent(), gravity), makeScaraDynamics(gravity),
          makePuma560Dynamics(gravity, true), makePuma560Dynamics(gravity, false), makeMixedChain(gravity)};
}

/// allTestModels() and every shipped URDF robot, imported (the named DH robots and the embedded files).
inline std::vector<SerialChainDynamics> allTestModelsAndShippedRobots() {
  std::vector<SerialChainDynamics> chains = allTestModels();
  for (const auto& kind : shippedUrdfRobotNames()) chains.push_back(importShippedUrdfRobot(kind).dynamics);
  return chains;
}

/// Model names for gtest parameters (index into allTestModels()).
inline std::string modelLabel(int index) {
  static const char* labels[] = {"planar_2link_chain", "scara", "puma560", "puma560_links_only", "mixed_chain"};
  return labels[index];
}
constexpr int kTestModelCount = 5;

/// Joint sines inside the limits: the middle of each revolute joint's limits plus `aboveMiddle` (d = 1 m for a
/// prismatic joint) plus 0.2 sin((1 + 0.3 j) t + 0.5 j).
inline std::unique_ptr<Trajectory> jointSines(const SerialChainDynamics& robot, double aboveMiddle) {
  std::vector<double> offsets;
  std::vector<std::vector<SineTerm>> terms;
  for (int j = 0; j < robot.dof(); ++j) {
    const DhJoint& joint = robot.chain().joint(j);
    offsets.push_back(joint.type == JointType::prismatic ? 1.0
                                                         : 0.5 * (joint.lowerLimit + joint.upperLimit) + aboveMiddle);
    terms.push_back({SineTerm{0.2, 1.0 + 0.3 * j, 0.5 * j}});
  }
  return makeSineSumTrajectory(offsets, terms, "joint sines");
}

}  // namespace armlab::testing
