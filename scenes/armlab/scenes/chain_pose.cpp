#include "armlab/scenes/chain_pose.hpp"

#include <string>

#include "armlab/util/error.hpp"

namespace armlab::scenes {

namespace {
void requirePlanarSizes(const std::vector<double>& linkLengths, ConstVectorRef q) {
  require(!linkLengths.empty(), "scene: the model has no link lengths to draw");
  require(static_cast<Eigen::Index>(linkLengths.size()) == q.size(),
          "scene: " + std::to_string(linkLengths.size()) + " link lengths but " + std::to_string(q.size()) +
              " joint positions");
}
}  // namespace

ChainPose planarChainPose(const std::vector<double>& linkLengths, ConstVectorRef q) {
  requirePlanarSizes(linkLengths, q);
  ChainPose pose;
  // Joint axes along the scene's −y: a rotation by +q about −y turns x towards +z, as the thesis's q turns x to y.
  const Eigen::Matrix3d axisToMinusY = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double angle = 0.0;
  for (std::size_t i = 0; i < linkLengths.size(); ++i) {
    angle += q[static_cast<Eigen::Index>(i)];
    const Eigen::Matrix3d planeRotation = Eigen::AngleAxisd(-angle, Eigen::Vector3d::UnitY()).toRotationMatrix();
    JointFrame joint;
    joint.pose.linear() = planeRotation * axisToMinusY;
    joint.pose.translation() = origin;
    pose.joints.push_back(joint);
    origin += planeRotation * Eigen::Vector3d(linkLengths[i], 0.0, 0.0);
    pose.endEffector.linear() = planeRotation;
    pose.endEffector.translation() = origin;
  }
  return pose;
}

Eigen::Vector3d planarEndEffectorPosition(const std::vector<double>& linkLengths, ConstVectorRef q) {
  requirePlanarSizes(linkLengths, q);
  double x = 0, z = 0, angle = 0;
  for (std::size_t i = 0; i < linkLengths.size(); ++i) {
    angle += q[static_cast<Eigen::Index>(i)];
    x += linkLengths[i] * std::cos(angle);
    z += linkLengths[i] * std::sin(angle);
  }
  return {x, 0.0, z};
}

double chainReach(const ChainPose& pose) {
  double reach = (pose.endEffector.translation() - pose.base.translation()).norm();
  double along = 0.0;
  Eigen::Vector3d previous = pose.base.translation();
  for (const auto& joint : pose.joints) {
    along += (joint.pose.translation() - previous).norm();
    previous = joint.pose.translation();
  }
  along += (pose.endEffector.translation() - previous).norm();
  return std::max(reach, along);
}

}  // namespace armlab::scenes
