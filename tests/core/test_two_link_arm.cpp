// Analytic properties of the 2-link arm (2.30): property 2.1 (M SPD), property 2.2 (Ṁ − 2N skew, thesis E1),
// G = ∂U/∂q, inverse ∘ forward dynamics = identity, parameter mappings (C1, E2).
#include <gtest/gtest.h>

#include <cmath>

#include "armlab/model/two_link_arm.hpp"
#include "armlab/util/error.hpp"

namespace armlab {
namespace {

std::vector<Eigen::Vector2d> configurationGrid() {
  std::vector<Eigen::Vector2d> grid;
  for (int i = 0; i < 13; ++i)
    for (int j = 0; j < 13; ++j) grid.emplace_back(-3.0 + 0.5 * i, -3.0 + 0.5 * j);
  return grid;
}

TEST(TwoLinkArm, MassMatrixSymmetricPositiveDefiniteOverGrid) {
  const TwoLinkArm arm;
  Matrix mass(2, 2);
  for (const auto& q : configurationGrid()) {
    arm.massMatrix(q, mass);
    EXPECT_DOUBLE_EQ(mass(0, 1), mass(1, 0));
    Eigen::SelfAdjointEigenSolver<Matrix> eigen(mass);
    EXPECT_GT(eigen.eigenvalues().minCoeff(), 0.0) << "q = " << q.transpose();
  }
}

// Ṁ from a central difference of M along the motion, independent of the analytic derivative.
Matrix massDerivative(const DynamicsModel& arm, const Vector& q, const Vector& qd) {
  const double h = 1e-6;
  Matrix plus(2, 2), minus(2, 2);
  arm.massMatrix(q + h * qd, plus);
  arm.massMatrix(q - h * qd, minus);
  return (plus - minus) / (2.0 * h);
}

TEST(TwoLinkArm, MassDerivativeMinusTwiceCoriolisIsSkewSymmetric) {  // thesis E1
  const TwoLinkArm arm;
  Matrix coriolis(2, 2);
  for (const auto& q : configurationGrid()) {
    const Vector qd = Eigen::Vector2d(1.3 - 0.2 * q[0], -0.7 + 0.3 * q[1]);
    arm.coriolisMatrix(q, qd, coriolis);
    const Matrix skew = massDerivative(arm, q, qd) - 2.0 * coriolis;
    EXPECT_LT((skew + skew.transpose()).cwiseAbs().maxCoeff(), 1e-7) << "q = " << q.transpose();
  }
}

TEST(TwoLinkArm, PrintedCoriolisIsNotSkewButGivesTheSameProduct) {  // thesis E1: why the printed N is not used
  const TwoLinkArm arm;
  const Vector q = Eigen::Vector2d(0.4, 1.1), qd = Eigen::Vector2d(2.0, -3.0);
  const double b = arm.lumped().epsilon * std::sin(q[1]);
  Matrix printed(2, 2);
  printed << -2 * b * qd[1], -b * qd[1], b * qd[0], 0.0;
  Matrix christoffel(2, 2);
  arm.coriolisMatrix(q, qd, christoffel);
  EXPECT_NEAR((printed * qd - christoffel * qd).norm(), 0.0, 1e-12);
  const Matrix skew = massDerivative(arm, q, qd) - 2.0 * printed;
  EXPECT_GT((skew + skew.transpose()).cwiseAbs().maxCoeff(), 1.0);
}

TEST(TwoLinkArm, GravityIsGradientOfPotential) {
  const TwoLinkArm arm;
  Vector gravity(2);
  const double h = 1e-6;
  for (const auto& q : configurationGrid()) {
    arm.gravity(q, gravity);
    for (int i = 0; i < 2; ++i) {
      Vector step = Vector::Zero(2);
      step[i] = h;
      const double numeric = (arm.potentialEnergy(q + step) - arm.potentialEnergy(q - step)) / (2 * h);
      EXPECT_NEAR(gravity[i], numeric, 1e-6);
    }
  }
}

TEST(TwoLinkArm, GravityOffInHorizontalPlane) {  // C13
  const TwoLinkArm arm(TwoLinkLumpedParameters{}, false);
  Vector gravity(2);
  arm.gravity(Eigen::Vector2d(0.3, -1.0), gravity);
  EXPECT_EQ(gravity.norm(), 0.0);
}

TEST(TwoLinkArm, InverseDynamicsUndoesForwardDynamics) {
  const TwoLinkArm arm;
  DynamicsData data(2);
  Vector torque(2);
  for (const auto& q : configurationGrid()) {
    const Vector qd = Eigen::Vector2d(0.5 * q[1], -0.8 + q[0]);
    const Vector tau = Eigen::Vector2d(10.0 * q[0] - 3.0, 7.0 + 2.0 * q[1]);
    arm.forwardDynamics(q, qd, tau, data);
    const Vector qdd = data.acceleration;
    arm.inverseDynamics(q, qd, qdd, data, torque);
    EXPECT_LT((torque - tau).norm(), 1e-10 * (1.0 + tau.norm()));
  }
}

TEST(TwoLinkArm, SpecialisedTermsMatchTheGenericPath) {
  const TwoLinkArm arm;
  DynamicsData fast(2), generic(2);
  const Vector q = Eigen::Vector2d(0.7, -2.1), qd = Eigen::Vector2d(-1.5, 0.25);
  arm.computeTerms(q, qd, fast);
  arm.DynamicsModel::computeTerms(q, qd, generic);
  EXPECT_LT((fast.mass - generic.mass).norm(), 1e-14);
  EXPECT_LT((fast.bias - generic.bias).norm(), 1e-12);
  const Vector tau = Eigen::Vector2d(3.0, -4.0);
  arm.forwardDynamics(q, qd, tau, fast);
  arm.DynamicsModel::forwardDynamics(q, qd, tau, generic);
  EXPECT_LT((fast.acceleration - generic.acceleration).norm(), 1e-12);
}

TEST(TwoLinkArm, ClosedFormLawTorquesEqualTheDefaultsBitForBit) {
  // The CTC and sliding-mode torques (inverseDynamics, referenceTorque) skip DynamicsData but must keep the default
  // path's arithmetic exactly: the preset outputs depend on it. Over the grid, with zero, positive and negative
  // velocities (sgn in F), and with gravity off.
  for (bool gravity : {true, false}) {
    const TwoLinkArm arm(TwoLinkLumpedParameters{}, gravity);
    DynamicsData data(2);
    Vector fast(2), generic(2);
    int compared = 0;
    for (const auto& q : configurationGrid()) {
      for (double speed : {0.0, 0.7, -1.3}) {
        const Vector qd = Eigen::Vector2d(speed * (1.0 + q[1]), -speed + 0.25 * q[0]);
        const Vector qdd = Eigen::Vector2d(3.0 * q[0] - 1.0, -2.0 + q[1]);
        const Vector qdr = Eigen::Vector2d(qd[0] + 0.1 * q[0], qd[1] - 0.3);
        arm.inverseDynamics(q, qd, qdd, data, fast);
        arm.DynamicsModel::inverseDynamics(q, qd, qdd, data, generic);
        EXPECT_EQ(fast[0], generic[0]);
        EXPECT_EQ(fast[1], generic[1]);
        arm.referenceTorque(q, qd, qdr, qdd, data, fast);
        arm.DynamicsModel::referenceTorque(q, qd, qdr, qdd, data, generic);
        EXPECT_EQ(fast[0], generic[0]);
        EXPECT_EQ(fast[1], generic[1]);
        // The by-value forms the CTC, hybrid and sliding-mode laws call on the 2-link arm (issue 16).
        const TwoLinkArm::JointPair reference = arm.referenceTorque(q, qd, {qdr[0], qdr[1]}, {qdd[0], qdd[1]});
        EXPECT_EQ(reference.first, generic[0]);
        EXPECT_EQ(reference.second, generic[1]);
        arm.DynamicsModel::inverseDynamics(q, qd, qdd, data, generic);
        const TwoLinkArm::JointPair inverse = arm.inverseDynamics(q, qd, qdd[0], qdd[1]);
        EXPECT_EQ(inverse.first, generic[0]);
        EXPECT_EQ(inverse.second, generic[1]);
        ++compared;
      }
    }
    EXPECT_GT(compared, 20);
  }
}

TEST(TwoLinkArm, FrictionIsViscousPlusCoulomb) {  // C2
  const TwoLinkArm arm;
  Vector friction(2);
  arm.friction(Eigen::Vector2d(2.0, -0.5), friction);
  EXPECT_DOUBLE_EQ(friction[0], 1.0 * 2.0 + 1.0);
  EXPECT_DOUBLE_EQ(friction[1], 1.0 * -0.5 - 1.0);
  arm.friction(Eigen::Vector2d(0.0, 0.0), friction);
  EXPECT_EQ(friction.norm(), 0.0);
}

TEST(TwoLinkArm, ThesisEquivalentPhysicalParametersReproduceTable22) {  // E2
  const TwoLinkLumpedParameters table;
  const auto lumped = TwoLinkPhysicalParameters::thesisEquivalent().toLumped();
  EXPECT_NEAR(lumped.alpha, table.alpha, 1e-12);
  EXPECT_NEAR(lumped.beta, table.beta, 1e-12);
  EXPECT_NEAR(lumped.epsilon, table.epsilon, 1e-12);
  EXPECT_NEAR(lumped.e1, table.e1, 1e-12);
  EXPECT_NEAR(lumped.e2, table.e2, 1e-12);
  const auto physical = TwoLinkPhysicalParameters::thesisEquivalent();
  for (int i = 0; i < 2; ++i) {
    EXPECT_GT(physical.mass[i], 0.0);
    EXPECT_GT(physical.inertia[i], 0.0);
  }
}

TEST(TwoLinkArm, MassPercentScalesAllLumpedParametersAlikeInBothForms) {  // C1
  const TwoLinkArm lumpedArm;
  const TwoLinkArm physicalArm(TwoLinkPhysicalParameters::thesisEquivalent());
  ModelUncertainty plus10;
  plus10.massPercent = 10.0;
  const auto a = lumpedArm.perturbed(plus10), b = physicalArm.perturbed(plus10);
  const auto& pa = static_cast<const TwoLinkArm&>(*a).lumped();
  const auto& pb = static_cast<const TwoLinkArm&>(*b).lumped();
  EXPECT_NEAR(pa.alpha, 1.1 * 22.2, 1e-12);
  EXPECT_NEAR(pa.e2, 1.1 * 15.0, 1e-12);
  EXPECT_NEAR(pa.alpha, pb.alpha, 1e-12);
  EXPECT_NEAR(pa.beta, pb.beta, 1e-12);
  EXPECT_NEAR(pa.epsilon, pb.epsilon, 1e-12);
  EXPECT_NEAR(pa.e1, pb.e1, 1e-12);
  EXPECT_NEAR(pa.e2, pb.e2, 1e-12);
}

TEST(TwoLinkArm, SingleLinkMassNeedsPhysicalParameters) {  // C1
  ModelUncertainty link2;
  link2.linkMassPercent = {0.0, 20.0};
  EXPECT_THROW(TwoLinkArm().perturbed(link2), InputError);
  const TwoLinkArm physicalArm(TwoLinkPhysicalParameters::thesisEquivalent());
  const auto plant = physicalArm.perturbed(link2);
  const auto& p = static_cast<const TwoLinkArm&>(*plant).lumped();
  // Only m2 (and I2) change: e1 = m2 lc2 scales by 1.2 while e2 = m1 lc1 + m2 l1 changes by 0.2 m2 l1 only.
  EXPECT_NEAR(p.e1, 1.2 * 8.75, 1e-12);
  const auto physical = TwoLinkPhysicalParameters::thesisEquivalent();
  EXPECT_NEAR(p.e2, 15.0 + 0.2 * physical.mass[1] * physical.length[0], 1e-12);
}

TEST(TwoLinkArm, PayloadActsAsPointMassAtTheTip) {
  const TwoLinkArm arm;
  ModelUncertainty payload;
  payload.payloadMass = 2.0;
  const auto plant = arm.perturbed(payload);
  // Static check: the extra gravity torque at joint 2 with the arm horizontal is m g l2.
  Vector before(2), after(2);
  const Vector q = Vector::Zero(2);
  arm.gravity(q, before);
  plant->gravity(q, after);
  EXPECT_NEAR(after[1] - before[1], 2.0 * 9.8 * arm.lumped().length2, 1e-10);
  EXPECT_NEAR(after[0] - before[0], 2.0 * 9.8 * (arm.lumped().length1 + arm.lumped().length2), 1e-10);
}

TEST(TwoLinkArm, RejectsParametersWithoutPositiveDefiniteInertia) {
  TwoLinkLumpedParameters bad;
  bad.epsilon = 20.0;  // αβ − β² − ε² < 0
  EXPECT_THROW(TwoLinkArm{bad}, InputError);
  TwoLinkLumpedParameters negativeFriction;
  negativeFriction.viscous[1] = -1.0;
  EXPECT_THROW(TwoLinkArm{negativeFriction}, InputError);
  TwoLinkLumpedParameters nan;
  nan.alpha = std::nan("");
  EXPECT_THROW(TwoLinkArm{nan}, InputError);
}

}  // namespace
}  // namespace armlab
