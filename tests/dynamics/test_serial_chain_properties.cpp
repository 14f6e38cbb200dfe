// Analytic properties of the serial-chain dynamics on every model: property 2.1 (M SPD), property 2.2 (Ṁ − 2N skew,
// thesis E1) with Ṁ by central differences, the Christoffel symmetry N(q, x) y = N(q, y) x, RNEA against the
// composite-body terms, inverse ∘ forward dynamics = identity, G = ∂U/∂q, energy balance of the frictionless chain.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "armlab/util/error.hpp"
#include "chain_test_models.hpp"

namespace armlab {
namespace {

using testing::allTestModels;
using testing::kTestModelCount;
using testing::modelLabel;

class ChainProperty : public ::testing::TestWithParam<int> {
 protected:
  SerialChainDynamics model() const { return allTestModels()[static_cast<std::size_t>(GetParam())]; }
  // Configurations drawn inside the limits (one turn for revolute joints) and rates of about 1 rad/s, fixed seed.
  static std::vector<std::pair<Vector, Vector>> states(const SerialChainDynamics& m, int count) {
    std::mt19937_64 random(42);
    std::normal_distribution<double> rate(0.0, 1.0);
    std::vector<std::pair<Vector, Vector>> result;
    for (int i = 0; i < count; ++i) {
      Vector q = sampleConfiguration(m.chain(), random, true);
      Vector qd(m.dof());
      for (int j = 0; j < m.dof(); ++j) qd[j] = rate(random);
      result.emplace_back(q, qd);
    }
    return result;
  }
  static double scaleOf(const Matrix& mass) { return std::max(1.0, mass.cwiseAbs().maxCoeff()); }
};

TEST_P(ChainProperty, MassMatrixIsSymmetricPositiveDefinite) {  // property 2.1
  const auto m = model();
  Matrix mass(m.dof(), m.dof());
  for (const auto& [q, qd] : states(m, 50)) {
    m.massMatrix(q, mass);
    EXPECT_EQ((mass - mass.transpose()).cwiseAbs().maxCoeff(), 0.0);
    const Eigen::SelfAdjointEigenSolver<Matrix> eigen(mass);
    EXPECT_GT(eigen.eigenvalues().minCoeff(), 0.0) << "q = " << q.transpose();
  }
}

TEST_P(ChainProperty, MassDerivativeMinusTwiceCoriolisIsSkewSymmetric) {  // property 2.2, thesis E1
  const auto m = model();
  const int n = m.dof();
  Matrix plus(n, n), minus(n, n), coriolis(n, n);
  const double h = 1e-6;
  for (const auto& [q, qd] : states(m, 30)) {
    m.massMatrix(q + h * qd, plus);
    m.massMatrix(q - h * qd, minus);
    const Matrix massRate = (plus - minus) / (2.0 * h);  // Ṁ along the motion, independent of N
    m.coriolisMatrix(q, qd, coriolis);
    const Matrix skew = massRate - 2.0 * coriolis;
    EXPECT_LT((skew + skew.transpose()).cwiseAbs().maxCoeff(), 1e-7 * scaleOf(plus)) << "q = " << q.transpose();
  }
}

TEST_P(ChainProperty, CoriolisMatrixIsTheChristoffelForm) {
  // Skew-symmetry and the right N q̇ leave N free up to a term T with T q̇ = 0 and T skew; the Christoffel form is
  // the one that is also symmetric in its two rate arguments: N(q, x) y = N(q, y) x.
  const auto m = model();
  const int n = m.dof();
  Matrix nx(n, n), ny(n, n);
  const auto pairs = states(m, 20);
  for (std::size_t i = 0; i + 1 < pairs.size(); ++i) {
    const Vector& q = pairs[i].first;
    const Vector& x = pairs[i].second;
    const Vector& y = pairs[i + 1].second;
    m.coriolisMatrix(q, x, nx);
    m.coriolisMatrix(q, y, ny);
    EXPECT_LT((nx * y - ny * x).cwiseAbs().maxCoeff(), 1e-10 * scaleOf(nx)) << "q = " << q.transpose();
  }
}

TEST_P(ChainProperty, RneaAgreesWithCompositeBodyTerms) {
  // Two algorithms: τ = M q̈ + N q̇ + G + F from the composite-body pass, and the recursive Newton–Euler pass.
  const auto m = model();
  const int n = m.dof();
  DynamicsData data(n);
  Vector rnea(n);
  std::mt19937_64 random(3);
  std::normal_distribution<double> normal(0.0, 2.0);
  for (const auto& [q, qd] : states(m, 30)) {
    Vector qdd(n);
    for (int j = 0; j < n; ++j) qdd[j] = normal(random);
    m.computeTerms(q, qd, data);
    m.inverseDynamics(q, qd, qdd, data, rnea);
    const Vector composite = data.mass * qdd + data.bias;
    EXPECT_LT((composite - rnea).cwiseAbs().maxCoeff(), 1e-10 * std::max(1.0, rnea.cwiseAbs().maxCoeff()));
    // Columns of M from the RNEA with q̇ = 0 and gravity cancelled out: M e_k = ID(q, 0, e_k) − ID(q, 0, 0).
    Vector zero = Vector::Zero(n), unitAcceleration = Vector::Zero(n), atRest(n), column(n);
    m.inverseDynamics(q, zero, zero, data, atRest);
    for (int k = 0; k < n; ++k) {
      unitAcceleration.setZero();
      unitAcceleration[k] = 1.0;
      m.inverseDynamics(q, zero, unitAcceleration, data, column);
      EXPECT_LT((column - atRest - data.mass.col(k)).cwiseAbs().maxCoeff(), 1e-10 * scaleOf(data.mass));
    }
    EXPECT_LT((atRest - data.gravity).cwiseAbs().maxCoeff(), 1e-10 * std::max(1.0, data.gravity.norm()));
  }
}

TEST_P(ChainProperty, ComputeTermsMatchesTheSeparateMethods) {
  const auto m = model();
  const int n = m.dof();
  DynamicsData data(n);
  Matrix mass(n, n), coriolis(n, n);
  Vector gravity(n), friction(n);
  for (const auto& [q, qd] : states(m, 10)) {
    m.computeTerms(q, qd, data);
    m.massMatrix(q, mass);
    m.coriolisMatrix(q, qd, coriolis);
    m.gravity(q, gravity);
    m.friction(qd, friction);
    EXPECT_EQ((data.mass - mass).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ((data.coriolis - coriolis).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ((data.gravity - gravity).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ((data.friction - friction).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_LT((data.bias - (coriolis * qd + gravity + friction)).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + data.bias.norm()));
  }
}

TEST_P(ChainProperty, InverseOfForwardDynamicsIsIdentity) {
  const auto m = model();
  const int n = m.dof();
  DynamicsData data(n);
  Vector torqueBack(n);
  std::mt19937_64 random(5);
  std::normal_distribution<double> normal(0.0, 10.0);
  for (const auto& [q, qd] : states(m, 30)) {
    Vector torque(n);
    for (int j = 0; j < n; ++j) torque[j] = normal(random);
    m.forwardDynamics(q, qd, torque, data);
    const Vector acceleration = data.acceleration;
    m.inverseDynamics(q, qd, acceleration, data, torqueBack);
    EXPECT_LT((torqueBack - torque).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + torque.cwiseAbs().maxCoeff()))
        << "q = " << q.transpose();
  }
}

TEST_P(ChainProperty, GravityIsGradientOfPotentialEnergy) {
  const auto m = model();
  const int n = m.dof();
  Vector gravity(n);
  const double h = 1e-6;
  for (const auto& [q, qd] : states(m, 30)) {
    m.gravity(q, gravity);
    for (int j = 0; j < n; ++j) {
      Vector plus = q, minus = q;
      plus[j] += h;
      minus[j] -= h;
      const double slope = (m.potentialEnergy(plus) - m.potentialEnergy(minus)) / (2.0 * h);
      EXPECT_NEAR(gravity[j], slope, 1e-6 * (1.0 + std::abs(gravity[j]))) << "joint " << j + 1;
    }
  }
}

TEST_P(ChainProperty, FrictionlessUnforcedChainConservesEnergy) {
  // RK4 written here (not the simulator's), dt = 0.5 ms over 0.5 s: the drift of kinetic + potential energy must be
  // far below the energy exchanged between the two (a wrong N or G breaks the balance at the percent level).
  ModelUncertainty frictionless;
  frictionless.viscousPercent = -100.0;
  frictionless.coulombPercent = -100.0;
  const auto nominal = model();
  const auto m = nominal.perturbed(frictionless);
  const int n = m->dof();
  DynamicsData data(n);
  const Vector zeroTorque = Vector::Zero(n);
  auto derivative = [&](const Vector& x) {
    m->forwardDynamics(x.head(n), x.tail(n), zeroTorque, data);
    Vector dx(2 * n);
    dx << x.tail(n), data.acceleration;
    return dx;
  };
  auto energy = [&](const Vector& x) { return m->kineticEnergy(x.head(n), x.tail(n)) + m->potentialEnergy(x.head(n)); };
  for (const auto& [q, qd] : states(nominal, 3)) {
    Vector x(2 * n);
    x << q, qd;
    const double initial = energy(x);
    double exchanged = 0.0;
    const double dt = 5e-4;
    for (int step = 0; step < 1000; ++step) {
      const Vector k1 = derivative(x), k2 = derivative(x + 0.5 * dt * k1), k3 = derivative(x + 0.5 * dt * k2),
                   k4 = derivative(x + dt * k3);
      x += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      exchanged = std::max(exchanged, std::abs(m->potentialEnergy(x.head(n)) - m->potentialEnergy(q)));
      exchanged = std::max(exchanged, std::abs(m->kineticEnergy(x.head(n), x.tail(n)) - m->kineticEnergy(q, qd)));
    }
    ASSERT_TRUE(x.allFinite());
    EXPECT_GT(exchanged, 1e-3) << "the test must exchange energy to mean anything";
    EXPECT_LT(std::abs(energy(x) - initial), 1e-7 * std::max(1.0, exchanged)) << "q0 = " << q.transpose();
  }
}

TEST_P(ChainProperty, MassPercentScalesLinkTermsExactly) {  // thesis C1
  // Every link mass and inertia +10 %: M (less the armature, a rotor inertia), N and G scale by 1.1; F does not.
  const auto m = model();
  const int n = m.dof();
  ModelUncertainty heavier;
  heavier.massPercent = 10.0;
  const auto scaled = m.perturbed(heavier);
  DynamicsData nominalData(n), scaledData(n);
  const Vector armature = m.parameters().armature.size() ? m.parameters().armature : Vector::Zero(n);
  for (const auto& [q, qd] : states(m, 10)) {
    m.computeTerms(q, qd, nominalData);
    scaled->computeTerms(q, qd, scaledData);
    const Matrix linkMass = nominalData.mass - Matrix(armature.asDiagonal());
    const Matrix scaledLinkMass = scaledData.mass - Matrix(armature.asDiagonal());
    EXPECT_LT((scaledLinkMass - 1.1 * linkMass).cwiseAbs().maxCoeff(), 1e-12 * scaleOf(nominalData.mass));
    EXPECT_LT((scaledData.coriolis - 1.1 * nominalData.coriolis).cwiseAbs().maxCoeff(),
              1e-12 * scaleOf(nominalData.coriolis));
    EXPECT_LT((scaledData.gravity - 1.1 * nominalData.gravity).cwiseAbs().maxCoeff(),
              1e-12 * (1.0 + nominalData.gravity.norm()));
    EXPECT_EQ((scaledData.friction - nominalData.friction).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST_P(ChainProperty, PayloadAddsPointMassAtTheEndEffector) {
  // Independent of the dynamics code: a point mass m at the end effector adds m Jvᵀ Jv to M and −m Jvᵀ g to G,
  // with Jv the position rows of the kinematic chain's geometric Jacobian (kinematics/kinematic_chain.hpp).
  const auto m = model();
  const int n = m.dof();
  ModelUncertainty payload;
  payload.payloadMass = 2.5;
  const auto loaded = m.perturbed(payload);
  Matrix mass(n, n), loadedMass(n, n);
  Vector gravity(n), loadedGravity(n);
  for (const auto& [q, qd] : states(m, 10)) {
    m.massMatrix(q, mass);
    loaded->massMatrix(q, loadedMass);
    m.gravity(q, gravity);
    loaded->gravity(q, loadedGravity);
    const Matrix linear = geometricJacobian(m.chain(), q).topRows<3>();
    EXPECT_LT((loadedMass - mass - 2.5 * linear.transpose() * linear).cwiseAbs().maxCoeff(), 1e-12 * scaleOf(mass));
    EXPECT_LT((loadedGravity - gravity + 2.5 * linear.transpose() * m.activeGravity()).cwiseAbs().maxCoeff(),
              1e-11 * (1.0 + gravity.norm()));
  }
}

TEST_P(ChainProperty, FrictionIsViscousPlusCoulombAndScalesWithItsPercent) {  // thesis C2
  const auto m = model();
  const int n = m.dof();
  ModelUncertainty change;
  change.viscousPercent = 20.0;
  change.coulombPercent = -50.0;
  const auto changed = m.perturbed(change);
  Vector qd = Vector::LinSpaced(n, -1.0, 1.0), friction(n), changedFriction(n);
  if (n % 2 == 1) {
    EXPECT_EQ(qd[n / 2], 0.0);  // sgn(0) = 0 is exercised
  }
  m.friction(qd, friction);
  changed->friction(qd, changedFriction);
  const auto& p = m.parameters();
  for (int j = 0; j < n; ++j) {
    const double v = p.viscous.size() ? p.viscous[j] : 0.0, c = p.coulomb.size() ? p.coulomb[j] : 0.0;
    const double sign = qd[j] > 0 ? 1.0 : (qd[j] < 0 ? -1.0 : 0.0);
    EXPECT_NEAR(friction[j], v * qd[j] + c * sign, 1e-14);
    EXPECT_NEAR(changedFriction[j], 1.2 * v * qd[j] + 0.5 * c * sign, 1e-14);
  }
}

INSTANTIATE_TEST_SUITE_P(AllModels, ChainProperty, ::testing::Range(0, kTestModelCount),
                         [](const ::testing::TestParamInfo<int>& info) { return modelLabel(info.param); });

TEST(SerialChainDynamics, GravityOffGivesZeroGravityAndPotential) {  // C13: horizontal plane
  for (const auto& m : allTestModels(false)) {
    Vector gravity(m.dof());
    const Vector q = 0.5 * (m.chain().lowerLimits() + m.chain().upperLimits());
    m.gravity(q, gravity);
    EXPECT_EQ(gravity.cwiseAbs().maxCoeff(), 0.0) << m.name();
    EXPECT_EQ(m.potentialEnergy(q), 0.0) << m.name();
  }
}

TEST(SerialChainDynamics, OneLinkMassChangeTouchesOnlyItsSupportingJoints) {  // thesis C1, per link
  // Link k contributes to M_ij only for i, j ≤ k: making only link 1 heavier changes M_11 alone.
  const auto scara = makeScaraDynamics();
  ModelUncertainty firstLink;
  firstLink.linkMassPercent = {50.0, 0.0, 0.0, 0.0};
  const auto changed = scara.perturbed(firstLink);
  Matrix mass(4, 4), changedMass(4, 4);
  const Vector q = (Vector(4) << 0.3, -0.8, 0.5, 1.1).finished();
  scara.massMatrix(q, mass);
  changed->massMatrix(q, changedMass);
  const Matrix difference = changedMass - mass;
  // Link 1 (10 kg bar of 1 m, centre of mass 0.5 m from the axis): ΔM_11 = 0.5 (I_zz + m 0.5²).
  const double expected = 0.5 * (10.0 * (1.0 + 0.01) / 12.0 + 10.0 * 0.25);
  EXPECT_NEAR(difference(0, 0), expected, 1e-12);
  const double elsewhere =
      difference.bottomRightCorner(3, 3).cwiseAbs().maxCoeff() + difference.row(0).tail(3).cwiseAbs().maxCoeff();
  EXPECT_LT(elsewhere, 1e-13);
  ModelUncertainty wrongCount;
  wrongCount.linkMassPercent = {10.0, 10.0};
  EXPECT_THROW(scara.perturbed(wrongCount), InputError);
}

TEST(SerialChainDynamics, LinkLengthsOnlyForPlanarChains) {
  const auto planar = makePlanarTwoLinkChain();
  const auto lengths = planar.linkLengths();
  ASSERT_EQ(lengths.size(), 2u);
  EXPECT_DOUBLE_EQ(lengths[0], TwoLinkPhysicalParameters::thesisEquivalent().length[0]);
  EXPECT_DOUBLE_EQ(lengths[1], TwoLinkPhysicalParameters::thesisEquivalent().length[1]);
  EXPECT_TRUE(makeScaraDynamics().linkLengths().empty());
  EXPECT_TRUE(makePuma560Dynamics().linkLengths().empty());
}

TEST(SerialChainDynamics, CombineInertiasAppliesTheParallelAxisTheorem) {
  // Two 1 kg points 1 m apart on x: mass 2, centre halfway, inertia about y and z 2 · 1 · 0.5² = 0.5.
  LinkInertia a, b;
  a.mass = 1.0;
  b.mass = 1.0;
  b.centreOfMass = Eigen::Vector3d(1.0, 0.0, 0.0);
  const LinkInertia both = combineInertias(a, b);
  EXPECT_DOUBLE_EQ(both.mass, 2.0);
  EXPECT_TRUE(both.centreOfMass.isApprox(Eigen::Vector3d(0.5, 0.0, 0.0)));
  EXPECT_TRUE(both.inertia.isApprox(Eigen::Vector3d(0.0, 0.5, 0.5).asDiagonal().toDenseMatrix()));
}

}  // namespace
}  // namespace armlab
