#include "armlab/kinematics/kinematic_chain.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "armlab/util/error.hpp"

namespace armlab {

namespace {

bool allFinite(const DhJoint& joint) {
  return std::isfinite(joint.thetaOffset) && std::isfinite(joint.dOffset) && std::isfinite(joint.a) &&
         std::isfinite(joint.alpha) && std::isfinite(joint.lowerLimit) && std::isfinite(joint.upperLimit);
}

}  // namespace

KinematicChain::KinematicChain(std::string name, std::vector<DhJoint> joints, TaskWeights naturalTask)
    : name_(std::move(name)), joints_(std::move(joints)), naturalTask_(naturalTask) {
  require(!joints_.empty(), "kinematic chain '" + name_ + "': the DH table is empty");
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    const DhJoint& joint = joints_[i];
    const std::string where = "kinematic chain '" + name_ + "', joint " + std::to_string(i + 1);
    require(allFinite(joint), where + ": DH parameters and limits must be finite");
    require(joint.lowerLimit <= joint.upperLimit, where + ": lower limit exceeds upper limit");
    cosAlpha_.push_back(std::cos(joint.alpha));
    sinAlpha_.push_back(std::sin(joint.alpha));
  }
  require(naturalTask_.allFinite() && (naturalTask_.array() >= 0).all(),
          "kinematic chain '" + name_ + "': task weights must be finite and non-negative");
}

Vector KinematicChain::lowerLimits() const {
  Vector limits(dof());
  for (int i = 0; i < dof(); ++i) limits[i] = joint(i).lowerLimit;
  return limits;
}

Vector KinematicChain::upperLimits() const {
  Vector limits(dof());
  for (int i = 0; i < dof(); ++i) limits[i] = joint(i).upperLimit;
  return limits;
}

double KinematicChain::reachBound() const {
  double bound = 0;
  for (const DhJoint& joint : joints_) {
    bound += std::abs(joint.a);
    if (joint.type == JointType::prismatic) {
      bound += std::max(std::abs(joint.dOffset + joint.lowerLimit), std::abs(joint.dOffset + joint.upperLimit));
    } else {
      bound += std::abs(joint.dOffset);
    }
  }
  return bound;
}

void KinematicChain::checkConfiguration(ConstVectorRef q, const char* what) const {
  require(q.size() == dof(), std::string(what) + " has " + std::to_string(q.size()) + " entries, chain '" + name_ +
                                 "' has " + std::to_string(dof()) + " joints");
  require(q.allFinite(), std::string(what) + " contains a non-finite value");
}

KinematicData::KinematicData(const KinematicChain& chain)
    : rotations(static_cast<std::size_t>(chain.dof() + 1), Eigen::Matrix3d::Identity()),
      origins(static_cast<std::size_t>(chain.dof() + 1), Eigen::Vector3d::Zero()),
      jacobian(6, chain.dof()) {
  jacobian.setZero();
}

Vector sampleConfiguration(const KinematicChain& chain, std::mt19937_64& random, bool oneTurn) {
  Vector q(chain.dof());
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < chain.dof(); ++i) {
    double lower = chain.joint(i).lowerLimit, upper = chain.joint(i).upperLimit;
    if (oneTurn && chain.joint(i).type == JointType::revolute && upper - lower > 2 * std::numbers::pi) {
      lower = std::max(lower, -std::numbers::pi);
      upper = std::min(upper, std::numbers::pi);
    }
    q[i] = lower + (upper - lower) * unit(random);
  }
  return q;
}

Eigen::Isometry3d dhTransform(const DhJoint& joint, double q) {
  const double theta = joint.type == JointType::revolute ? joint.thetaOffset + q : joint.thetaOffset;
  const double d = joint.type == JointType::prismatic ? joint.dOffset + q : joint.dOffset;
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = std::cos(joint.alpha), sa = std::sin(joint.alpha);
  Eigen::Matrix4d a;
  // eq. (3.12) with thesis E8: the (2,2) entry is +cos θ cos α.
  a << ct, -st * ca, st * sa, joint.a * ct,
       st, ct * ca, -ct * sa, joint.a * st,
       0, sa, ca, d,
       0, 0, 0, 1;
  Eigen::Isometry3d transform;
  transform.matrix() = a;
  return transform;
}

void dhStep(const KinematicChain& chain, int i, double q, const Eigen::Matrix3d& rotation,
            const Eigen::Vector3d& origin, Eigen::Matrix3d& nextRotation, Eigen::Vector3d& nextOrigin) {
  const DhJoint& joint = chain.joint(i);
  const double theta = joint.type == JointType::revolute ? joint.thetaOffset + q : joint.thetaOffset;
  const double d = joint.type == JointType::prismatic ? joint.dOffset + q : joint.dOffset;
  dhStepWithTrig(chain, i, std::cos(theta), std::sin(theta), d, rotation, origin, nextRotation, nextOrigin);
}

void dhStepWithTrig(const KinematicChain& chain, int i, double ct, double st, double d, const Eigen::Matrix3d& rotation,
                    const Eigen::Vector3d& origin, Eigen::Matrix3d& nextRotation, Eigen::Vector3d& nextOrigin) {
  const DhJoint& joint = chain.joint(i);
  const double ca = chain.cosAlpha(i), sa = chain.sinAlpha(i);
  Eigen::Matrix3d local;
  // eq. (3.12) with thesis E8, rotation block and translation column.
  local << ct, -st * ca, st * sa,
           st, ct * ca, -ct * sa,
           0, sa, ca;
  const Eigen::Vector3d offset(joint.a * ct, joint.a * st, d);
  nextOrigin.noalias() = rotation * offset;
  nextOrigin += origin;
  nextRotation.noalias() = rotation * local;
}

void computeFrames(const KinematicChain& chain, ConstVectorRef q, KinematicData& data) {
  data.rotations[0].setIdentity();
  data.origins[0].setZero();
  for (int i = 0; i < chain.dof(); ++i) {
    const auto index = static_cast<std::size_t>(i);
    dhStep(chain, i, q[i], data.rotations[index], data.origins[index], data.rotations[index + 1],
           data.origins[index + 1]);
  }
}

void computeFramesAndJacobian(const KinematicChain& chain, ConstVectorRef q, KinematicData& data) {
  computeFrames(chain, q, data);
  const int n = chain.dof();
  const Eigen::Vector3d& endEffector = data.origins[static_cast<std::size_t>(n)];
  for (int i = 0; i < n; ++i) {
    const auto index = static_cast<std::size_t>(i);
    const Eigen::Vector3d axis = data.rotations[index].col(2);  // z_{i−1}, the axis of joint i (3.25)
    if (chain.joint(i).type == JointType::revolute) {
      data.jacobian.col(i).head<3>() = axis.cross(endEffector - data.origins[index]);
      data.jacobian.col(i).tail<3>() = axis;
    } else {
      data.jacobian.col(i).head<3>() = axis;
      data.jacobian.col(i).tail<3>().setZero();
    }
  }
}

Eigen::Isometry3d forwardKinematics(const KinematicChain& chain, ConstVectorRef q) {
  chain.checkConfiguration(q);
  KinematicData data(chain);
  computeFrames(chain, q, data);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = data.rotations.back();
  pose.translation() = data.origins.back();
  return pose;
}

Matrix geometricJacobian(const KinematicChain& chain, ConstVectorRef q) {
  chain.checkConfiguration(q);
  KinematicData data(chain);
  computeFramesAndJacobian(chain, q, data);
  return data.jacobian;
}

std::vector<JointFrame> jointFrames(const KinematicChain& chain, ConstVectorRef q) {
  chain.checkConfiguration(q);
  KinematicData data(chain);
  computeFrames(chain, q, data);
  std::vector<JointFrame> frames;
  for (int i = 0; i <= chain.dof(); ++i) {
    const auto index = static_cast<std::size_t>(i);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = data.rotations[index];
    pose.translation() = data.origins[index];
    const JointType next = i < chain.dof() ? chain.joint(i).type : JointType::revolute;
    frames.push_back({pose, next});
  }
  return frames;
}

Eigen::Vector3d rollPitchYaw(const Eigen::Matrix3d& r) {
  // Inverse of (3.19), R = Rz(φz) Ry(φy) Rx(φx): r31 = −sin φy, r32/r33 = tan φx, r21/r11 = tan φz.
  const double pitch = std::atan2(-r(2, 0), std::hypot(r(0, 0), r(1, 0)));
  double roll = 0, yaw = 0;
  if (std::hypot(r(0, 0), r(1, 0)) > 1e-12) {
    roll = std::atan2(r(2, 1), r(2, 2));
    yaw = std::atan2(r(1, 0), r(0, 0));
  } else {
    // Gimbal lock (φy = ±π/2): only φz ∓ φx is defined; report it in φz with φx = 0.
    yaw = std::atan2(-r(0, 1), r(1, 1));
  }
  return {roll, pitch, yaw};
}

Eigen::Matrix3d rotationFromRollPitchYaw(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Matrix<double, 6, 1> positionAndRollPitchYaw(const Eigen::Isometry3d& pose) {
  Eigen::Matrix<double, 6, 1> result;
  result << pose.translation(), rollPitchYaw(pose.linear());
  return result;
}

Eigen::Isometry3d poseFromPositionAndRollPitchYaw(const Eigen::Matrix<double, 6, 1>& xyzRpy) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = xyzRpy.head<3>();
  pose.linear() = rotationFromRollPitchYaw(xyzRpy.tail<3>());
  return pose;
}

namespace {

// log map of SO(3), robust near 0 and π.
Eigen::Vector3d rotationVector(const Eigen::Matrix3d& r) {
  const double cosAngle = std::clamp((r.trace() - 1.0) * 0.5, -1.0, 1.0);
  const Eigen::Vector3d skew(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));
  const double sinAngleTimes2 = skew.norm();
  if (cosAngle > 0.99) {
    // Small angle: angle / (2 sin angle) → 1/2 + angle²/12; use the exact ratio via atan2 for accuracy.
    const double angle = std::atan2(0.5 * sinAngleTimes2, cosAngle);
    const double scale = angle < 1e-8 ? 0.5 + angle * angle / 12.0 : angle / sinAngleTimes2;
    return scale * skew;
  }
  if (cosAngle > -0.99) {
    const double angle = std::acos(cosAngle);
    return (angle / sinAngleTimes2) * skew;
  }
  // Near π the skew part vanishes: take the axis from the symmetric part.
  const double angle = std::atan2(0.5 * sinAngleTimes2, cosAngle);
  Eigen::Matrix3d symmetric = 0.5 * (r + r.transpose()) - cosAngle * Eigen::Matrix3d::Identity();
  Eigen::Index column = 0;
  symmetric.diagonal().maxCoeff(&column);
  Eigen::Vector3d axis = symmetric.col(column).normalized();
  if (axis.dot(skew) < 0) axis = -axis;
  return angle * axis;
}

}  // namespace

Eigen::Matrix<double, 6, 1> poseError(const Eigen::Isometry3d& target, const Eigen::Isometry3d& current) {
  Eigen::Matrix<double, 6, 1> error;
  error.head<3>() = target.translation() - current.translation();
  error.tail<3>() = rotationVector(target.linear() * current.linear().transpose());
  return error;
}

namespace {

Matrix weightedRows(ConstMatrixRef jacobian, const TaskWeights& weights) {
  require(jacobian.rows() == 6, "Jacobian must have 6 rows");
  int active = 0;
  for (int r = 0; r < 6; ++r) active += weights[r] != 0.0 ? 1 : 0;
  Matrix rows(active, jacobian.cols());
  int k = 0;
  for (int r = 0; r < 6; ++r) {
    if (weights[r] != 0.0) rows.row(k++) = weights[r] * jacobian.row(r);
  }
  return rows;
}

}  // namespace

double manipulability(ConstMatrixRef jacobian, const TaskWeights& weights) {
  const Matrix rows = weightedRows(jacobian, weights);
  if (rows.rows() == 0) return 0.0;
  const Eigen::JacobiSVD<Matrix> svd(rows);
  return svd.singularValues().prod();
}

double smallestSingularValue(ConstMatrixRef jacobian, const TaskWeights& weights) {
  const Matrix rows = weightedRows(jacobian, weights);
  if (rows.rows() == 0) return 0.0;
  const Eigen::JacobiSVD<Matrix> svd(rows);
  return svd.singularValues().minCoeff();
}

}  // namespace armlab
