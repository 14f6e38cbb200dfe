// Kinematic chains (issue 4): FK against the product of DH matrices and the thesis's closed forms, the geometric
// Jacobian against finite differences and (3.27), and both against Orocos KDL.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include "armlab/kinematics/kinematic_chain.hpp"
#include "armlab/kinematics/models.hpp"
#include "armlab/util/error.hpp"
#include "kdl_bridge.hpp"

namespace armlab {
namespace {

constexpr double kPi = std::numbers::pi;

// A_i built from elementary transforms, independently of the hand-written matrix of dhTransform().
Eigen::Isometry3d elementaryDh(const DhJoint& joint, double q) {
  const double theta = joint.type == JointType::revolute ? joint.thetaOffset + q : joint.thetaOffset;
  const double d = joint.type == JointType::prismatic ? joint.dOffset + q : joint.dOffset;
  return Eigen::Isometry3d(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ())) *
         Eigen::Translation3d(0, 0, d) * Eigen::Translation3d(joint.a, 0, 0) *
         Eigen::AngleAxisd(joint.alpha, Eigen::Vector3d::UnitX());
}

class EveryModel : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryModel, ForwardKinematicsEqualsProductOfDhMatrices) {
  const KinematicChain chain = makeKinematicModel(GetParam());
  std::mt19937_64 random(42);
  for (int sample = 0; sample < 200; ++sample) {
    const Vector q = sampleConfiguration(chain, random);
    Eigen::Isometry3d product = Eigen::Isometry3d::Identity();
    for (int i = 0; i < chain.dof(); ++i) {
      EXPECT_TRUE(dhTransform(chain.joint(i), q[i]).isApprox(elementaryDh(chain.joint(i), q[i]), 1e-14));
      product = product * elementaryDh(chain.joint(i), q[i]);
    }
    EXPECT_LT((forwardKinematics(chain, q).matrix() - product.matrix()).norm(), 1e-12);
  }
}

TEST_P(EveryModel, JacobianMatchesFiniteDifferences) {
  const KinematicChain chain = makeKinematicModel(GetParam());
  std::mt19937_64 random(7);
  const double h = 1e-6;
  for (int sample = 0; sample < 50; ++sample) {
    const Vector q = sampleConfiguration(chain, random);
    const Matrix jacobian = geometricJacobian(chain, q);
    for (int i = 0; i < chain.dof(); ++i) {
      Vector plus = q, minus = q;
      plus[i] += h;
      minus[i] -= h;
      const Eigen::Isometry3d tPlus = forwardKinematics(chain, plus), tMinus = forwardKinematics(chain, minus);
      const Eigen::Vector3d linear = (tPlus.translation() - tMinus.translation()) / (2 * h);
      // ω from the rotation between the two samples: log(R+ R−ᵀ) / 2h.
      const Eigen::AngleAxisd delta(tPlus.linear() * tMinus.linear().transpose());
      const Eigen::Vector3d angular = delta.axis() * delta.angle() / (2 * h);
      EXPECT_LT((jacobian.col(i).head<3>() - linear).norm(), 1e-7) << "joint " << i;
      EXPECT_LT((jacobian.col(i).tail<3>() - angular).norm(), 1e-7) << "joint " << i;
    }
  }
}

TEST_P(EveryModel, AgreesWithOrocosKdl) {
  const KinematicChain chain = makeKinematicModel(GetParam());
  const KDL::Chain kdlChain = toKdlChain(chain);
  ASSERT_EQ(static_cast<int>(kdlChain.getNrOfJoints()), chain.dof());
  KDL::ChainFkSolverPos_recursive fk(kdlChain);
  KDL::ChainJntToJacSolver jacobianSolver(kdlChain);
  std::mt19937_64 random(2024);
  for (int sample = 0; sample < 500; ++sample) {
    const Vector q = sampleConfiguration(chain, random);
    KDL::JntArray kdlQ(chain.dof());
    kdlQ.data = q;
    KDL::Frame frame;
    ASSERT_GE(fk.JntToCart(kdlQ, frame), 0);
    KDL::Jacobian kdlJacobian(chain.dof());
    ASSERT_GE(jacobianSolver.JntToJac(kdlQ, kdlJacobian), 0);
    EXPECT_LT((forwardKinematics(chain, q).matrix() - toEigen(frame).matrix()).norm(), 1e-12);
    EXPECT_LT((geometricJacobian(chain, q) - kdlJacobian.data).norm(), 1e-12);
  }
}

TEST_P(EveryModel, JointFramesStartAtBaseAndEndAtEndEffector) {
  const KinematicChain chain = makeKinematicModel(GetParam());
  std::mt19937_64 random(3);
  const Vector q = sampleConfiguration(chain, random);
  const std::vector<JointFrame> frames = jointFrames(chain, q);
  ASSERT_EQ(static_cast<int>(frames.size()), chain.dof() + 1);
  EXPECT_TRUE(frames.front().pose.isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_TRUE(frames.back().pose.isApprox(forwardKinematics(chain, q), 1e-14));
  for (int i = 0; i < chain.dof(); ++i) EXPECT_EQ(frames[static_cast<std::size_t>(i)].nextJointType, chain.joint(i).type);
}

INSTANTIATE_TEST_SUITE_P(Kinematics, EveryModel, ::testing::ValuesIn(kinematicModelNames()));

TEST(PlanarTwoLink, MatchesEquations310And311) {
  const KinematicChain chain = makePlanarTwoLink(1.0, 1.0);
  std::mt19937_64 random(11);
  for (int sample = 0; sample < 100; ++sample) {
    const Vector q = sampleConfiguration(chain, random);
    const Eigen::Vector3d p = forwardKinematics(chain, q).translation();
    EXPECT_NEAR(p.x(), std::cos(q[0]) + std::cos(q[0] + q[1]), 1e-14);
    EXPECT_NEAR(p.y(), std::sin(q[0]) + std::sin(q[0] + q[1]), 1e-14);
    EXPECT_NEAR(p.z(), 0.0, 1e-15);
  }
}

TEST(Scara, MatchesEquation318WithErrataE9E10) {
  const ScaraParameters parameters;
  const KinematicChain chain = makeScara(parameters);
  std::mt19937_64 random(5);
  for (int sample = 0; sample < 100; ++sample) {
    const Vector q = sampleConfiguration(chain, random);
    const Eigen::Isometry3d pose = forwardKinematics(chain, q);
    const double t12 = q[0] + q[1];
    const double t124 = q[0] + q[1] - q[3];  // thesis E9: θ1 + θ2 − θ4
    EXPECT_NEAR(pose.translation().x(), parameters.l2 * std::cos(t12) + parameters.l11 * std::cos(q[0]), 1e-13);
    EXPECT_NEAR(pose.translation().y(), parameters.l2 * std::sin(t12) + parameters.l11 * std::sin(q[0]), 1e-13);
    EXPECT_NEAR(pose.translation().z(), parameters.l12 + q[2] - parameters.l4, 1e-13);  // thesis E10
    Eigen::Matrix3d expected;
    expected << std::cos(t124), std::sin(t124), 0, std::sin(t124), -std::cos(t124), 0, 0, 0, -1;
    EXPECT_LT((pose.linear() - expected).norm(), 1e-13);
    // (3.20)–(3.22): the standard extraction gives φx = ±π, φy = 0, φz = θ124 (see docs/kinematics.md).
    const Eigen::Vector3d rpy = rollPitchYaw(pose.linear());
    EXPECT_NEAR(std::abs(rpy[0]), kPi, 1e-12);
    EXPECT_NEAR(rpy[1], 0.0, 1e-12);
    EXPECT_NEAR(std::remainder(rpy[2] - t124, 2 * kPi), 0.0, 1e-12);
  }
}

TEST(Scara, JacobianMatchesEquation327WithErratumE10) {
  const KinematicChain chain = makeScara();
  Vector q(4);
  q << 0.3, 0.7, 0.5, -0.2;
  const Matrix jacobian = geometricJacobian(chain, q);
  const double s1 = std::sin(q[0]), c1 = std::cos(q[0]), s12 = std::sin(q[0] + q[1]), c12 = std::cos(q[0] + q[1]);
  Matrix expected(6, 4);
  expected << -s12 - s1, -s12, 0, 0,
              c12 + c1, c12, 0, 0,
              0, 0, 1, 0,  // thesis E10: ∂Z/∂d3 = +1 (printed −1)
              0, 0, 0, 0,
              0, 0, 0, 0,
              1, 1, 0, -1;
  EXPECT_LT((jacobian - expected).norm(), 1e-13);
}

TEST(Scara, SingularAtTheta2ZeroAndPi) {
  const KinematicChain chain = makeScara();
  for (double theta2 : {0.0, kPi, -kPi}) {
    Vector q(4);
    q << 0.4, theta2, 1.0, 0.3;
    const Matrix jacobian = geometricJacobian(chain, q);
    EXPECT_LT(smallestSingularValue(jacobian, chain.naturalTask()), 1e-12) << "θ2 = " << theta2;
    EXPECT_LT(manipulability(jacobian, chain.naturalTask()), 1e-12);
  }
  // Away from them the 4×4 task Jacobian has |det| = L11 L2 |sin θ2| (from (3.28)).
  for (double theta2 : {0.3, 1.2, 2.0, -0.8}) {
    Vector q(4);
    q << -0.4, theta2, 0.5, 1.3;
    const Matrix jacobian = geometricJacobian(chain, q);
    EXPECT_NEAR(manipulability(jacobian, chain.naturalTask()), std::abs(std::sin(theta2)), 1e-12);
    EXPECT_GT(smallestSingularValue(jacobian, chain.naturalTask()), 1e-3);
  }
}

TEST(RollPitchYaw, RoundTripAndEquation319Order) {
  std::mt19937_64 random(9);
  std::uniform_real_distribution<double> angle(-3.0, 3.0), pitch(-1.5, 1.5);
  for (int sample = 0; sample < 200; ++sample) {
    const Eigen::Vector3d rpy(angle(random), pitch(random), angle(random));
    const Eigen::Matrix3d r = rotationFromRollPitchYaw(rpy);
    // (3.19): Rot(Z, φz) Rot(Y, φy) Rot(X, φx); r31 = −sin φy, r32 = sin φx cos φy, r33 = cos φx cos φy.
    EXPECT_NEAR(r(2, 0), -std::sin(rpy[1]), 1e-14);
    EXPECT_NEAR(r(2, 1), std::sin(rpy[0]) * std::cos(rpy[1]), 1e-14);
    EXPECT_NEAR(r(0, 0), std::cos(rpy[1]) * std::cos(rpy[2]), 1e-14);
    EXPECT_LT((rollPitchYaw(r) - rpy).norm(), 1e-12);
  }
}

TEST(PoseError, IsTheRotationVectorEvenNearPi) {
  Eigen::Isometry3d current = Eigen::Isometry3d::Identity();
  for (double angle : {1e-9, 0.1, 2.0, kPi - 1e-7, kPi}) {
    const Eigen::Vector3d axis = Eigen::Vector3d(1, -2, 0.5).normalized();
    Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
    target.linear() = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    target.translation() << 1, 2, 3;
    const auto error = poseError(target, current);
    EXPECT_LT((error.head<3>() - Eigen::Vector3d(1, 2, 3)).norm(), 1e-15);
    EXPECT_LT((error.tail<3>() - angle * axis).norm(), 1e-9) << "angle " << angle;
  }
}

TEST(KinematicChainInput, RejectsBadTablesAndConfigurations) {
  EXPECT_THROW(KinematicChain("empty", {}), InputError);
  DhJoint bad;
  bad.lowerLimit = 1;
  bad.upperLimit = -1;
  EXPECT_THROW(KinematicChain("limits", {bad}), InputError);
  DhJoint nan;
  nan.a = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(KinematicChain("nan", {nan}), InputError);
  EXPECT_THROW(makePlanarTwoLink(-1.0, 1.0), InputError);
  EXPECT_THROW(makeKinematicModel("no_such_arm"), InputError);
  const KinematicChain chain = makeScara();
  EXPECT_THROW(forwardKinematics(chain, Vector::Zero(3)), InputError);
  Vector q = Vector::Zero(4);
  q[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(geometricJacobian(chain, q), InputError);
  EXPECT_THROW(jointFrames(chain, Vector::Zero(5)), InputError);
}

}  // namespace
}  // namespace armlab
