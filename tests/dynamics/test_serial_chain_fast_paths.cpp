// The paths that compute only what each caller needs (issue 16) against the full-terms path they replace, on every
// test chain and every shipped robot (the named DH robots and the embedded URDF ones):
// - the computed-torque laws' torque M v + N q̇ + G + F as inverse dynamics (RNEA) at q̈ = v;
// - the sliding-mode law's M q̈_r + N(q, q̇) q̇_r + G + F by one recursion, without the matrix N (thesis E1);
// - the plant's q̈ by the articulated-body algorithm, without M or N; and M (CRBA) + the bias by the RNEA at q̈ = 0
//   + Cholesky, which it was measured against;
// - the derivatives of the inverse dynamics and M in joint frames, and the EKF's one-pass forward dynamics with the
//   derivatives in closed form on the base-frame composites.
// The RNEA and the reference-torque recursion run in joint frames (issue 13's speed target), the terms and the ABA
// in the base frame: independent paths.
// The new paths sum the same terms in another order (no term is dropped or approximated), so they may differ from
// the old ones in the last digits only: bounded here at 1e-12 relative. The 2-link closed form (TwoLinkArm) keeps
// the old arithmetic: its controller torques are asserted equal bit for bit.
#include <gtest/gtest.h>

#include <random>

#include "armlab/control/registry.hpp"
#include "armlab/model/robot_library.hpp"
#include "armlab/model/two_link_arm.hpp"
#include "armlab/model/urdf_import.hpp"
#include "chain_test_models.hpp"

namespace armlab {
namespace {

std::vector<SerialChainDynamics> everyChain() { return testing::allTestModelsAndShippedRobots(); }

struct RandomState {
  Vector q, qd, a, b;  // a, b: an acceleration and a second rate (q̈ or v, q̇_r)
};

std::vector<RandomState> randomStates(const SerialChainDynamics& m, int count) {
  std::mt19937_64 random(16);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<RandomState> states;
  for (int i = 0; i < count; ++i) {
    RandomState s{sampleConfiguration(m.chain(), random, true), Vector(m.dof()), Vector(m.dof()), Vector(m.dof())};
    for (int j = 0; j < m.dof(); ++j) {
      s.qd[j] = 2.0 * normal(random);
      s.a[j] = 10.0 * normal(random);
      s.b[j] = 2.0 * normal(random);
    }
    states.push_back(s);
  }
  return states;
}

// |x − y| ≤ 1e-12 (|y| + scale): relative to the vector's magnitude (an entry near zero is a cancellation of terms of
// the size of the others).
void expectClose(const Vector& x, const Vector& y, double scale, const std::string& what) {
  const double bound = 1e-12 * (y.cwiseAbs().maxCoeff() + scale);
  EXPECT_LE((x - y).cwiseAbs().maxCoeff(), bound) << what << ": " << x.transpose() << " vs " << y.transpose();
}

// Runs check(model, data, state) on 40 random states of every chain, `data` sized for the model.
template <typename Check>
void onEveryChainState(Check check) {
  for (const auto& m : everyChain()) {
    DynamicsData data(m.dof());
    for (const auto& s : randomStates(m, 40)) check(m, data, s);
  }
}

TEST(ChainFastPaths, ComputedTorqueByRneaEqualsTheTermsForm) {
  onEveryChainState([](const SerialChainDynamics& m, DynamicsData& data, const RandomState& s) {
    m.computeTerms(s.q, s.qd, data);
    const Vector terms = data.bias + data.mass * s.a;  // the CTC law's old torque (2.35)
    Vector fast(m.dof());
    m.inverseDynamics(s.q, s.qd, s.a, data, fast);
    expectClose(fast, terms, (data.mass * s.a).cwiseAbs().maxCoeff(), m.name() + " CTC torque");
  });
}

TEST(ChainFastPaths, ReferenceTorqueEqualsTheChristoffelTermsForm) {
  onEveryChainState([](const SerialChainDynamics& m, DynamicsData& data, const RandomState& s) {
    const int n = m.dof();
    Vector fast(n);
    m.computeTerms(s.q, s.qd, data);
    // (2.53): M q̈_r + N(q, q̇) q̇_r + G + F with the full Christoffel matrix.
    const Vector terms = data.gravity + data.friction + data.mass * s.a + data.coriolis * s.b;
    m.referenceTorque(s.q, s.qd, s.b, s.a, data, fast);
    const double scale = (data.mass * s.a).cwiseAbs().maxCoeff() + (data.coriolis * s.b).cwiseAbs().maxCoeff();
    expectClose(fast, terms, scale, m.name() + " reference torque");
    // With q̇_r = q̇ it is the inverse dynamics (B_i v_i = v_i ×* Y_i v_i).
    Vector inverse(n);
    m.inverseDynamics(s.q, s.qd, s.a, data, inverse);
    m.referenceTorque(s.q, s.qd, s.qd, s.a, data, fast);
    expectClose(fast, inverse, scale, m.name() + " reference torque at q̇_r = q̇");
  });
}

TEST(ChainFastPaths, ForwardDynamicsEqualsTheTermsForm) {
  onEveryChainState([](const SerialChainDynamics& m, DynamicsData& data, const RandomState& s) {
    const int n = m.dof();
    m.computeTerms(s.q, s.qd, data);
    const Matrix mass = data.mass;
    const Vector bias = data.bias;
    const Vector torque = bias + mass * s.a;  // then q̈ = a
    const Vector terms = mass.llt().solve(torque - bias);  // the old path: M and N q̇ + G + F from computeTerms
    DynamicsData fresh(n);
    m.forwardDynamics(s.q, s.qd, torque, fresh);  // the articulated-body algorithm
    // The solve amplifies the bias's rounding by the condition number of M: compare in torque space, M q̈.
    expectClose(mass * fresh.acceleration, mass * terms, torque.cwiseAbs().maxCoeff(), m.name() + " M q̈ (ABA)");
    EXPECT_LE((fresh.acceleration - s.a).cwiseAbs().maxCoeff(), 1e-8 * (1.0 + s.a.cwiseAbs().maxCoeff()))
        << m.name();
    // The alternative it was measured against: M by the same CRBA (bit for bit) and the bias by the RNEA at q̈ = 0.
    SerialChainData workspace(m.chain());
    Matrix crbaMass(n, n);
    Vector rneaBias(n);
    computeMassMatrixAndBias(m, workspace, s.q, s.qd, crbaMass, rneaBias);
    EXPECT_EQ((crbaMass - mass).cwiseAbs().maxCoeff(), 0.0) << m.name();
    expectClose(rneaBias, bias, 1.0, m.name() + " bias");
    const Vector cholesky = crbaMass.llt().solve(torque - rneaBias);
    expectClose(mass * cholesky, mass * terms, torque.cwiseAbs().maxCoeff(), m.name() + " M q̈ (CRBA + RNEA)");
    // M by composite rigid bodies in joint frames (the EKF's) against the base-frame CRBA.
    Matrix jointFrameMass(n, n);
    computeJointFrameMassMatrix(m, workspace, s.q, s.qd, jointFrameMass);
    EXPECT_LE((jointFrameMass - mass).cwiseAbs().maxCoeff(), 1e-12 * mass.cwiseAbs().maxCoeff()) << m.name();
  });
}

// The exact derivatives of the inverse dynamics (forward-mode recursions in joint frames, the EKF's Jacobian):
// ∂τ/∂q̇ against 2N + V from the terms (the same sums in another order: 1e-12
// relative), ∂τ/∂q against Richardson-extrapolated central differences of the RNEA (truncation O(h⁴) ≈ 1e-12 at
// h = 1e-3 rad, rounding ≈ 1e-13 / h: bounded at 1e-8 relative, where a wrong term is of the order of the others).
TEST(ChainFastPaths, InverseDynamicsDerivativesEqualTermsAndDifferences) {
  onEveryChainState([](const SerialChainDynamics& m, DynamicsData& data, const RandomState& s) {
    const int n = m.dof();
    SerialChainData workspace(m.chain());
    Matrix byPosition(n, n), byVelocity(n, n);
    computeInverseDynamicsDerivatives(m, workspace, s.q, s.qd, s.a, byPosition, byVelocity);
    m.computeTerms(s.q, s.qd, data);
    const double massScale = data.mass.cwiseAbs().maxCoeff();
    Matrix expectedVelocity = 2.0 * data.coriolis;
    Vector two = Vector::Constant(n, 2.0), one = Vector::Ones(n), f2(n), f1(n);
    m.friction(two, f2);
    m.friction(one, f1);
    expectedVelocity.diagonal() += f2 - f1;  // the viscous slopes
    const double velocityScale = expectedVelocity.cwiseAbs().maxCoeff() + massScale;
    EXPECT_LE((byVelocity - expectedVelocity).cwiseAbs().maxCoeff(), 1e-12 * velocityScale) << m.name() << " ∂τ/∂q̇";
    auto torqueAt = [&](const Vector& q) {
      Vector torque(n);
      m.inverseDynamics(q, s.qd, s.a, data, torque);
      return torque;
    };
    auto central = [&](int j, double h) {
      Vector up = s.q, down = s.q;
      up[j] += h;
      down[j] -= h;
      return Vector((torqueAt(up) - torqueAt(down)) / (up[j] - down[j]));
    };
    Matrix differences(n, n);
    for (int j = 0; j < n; ++j) differences.col(j) = (4.0 * central(j, 5e-4) - central(j, 1e-3)) / 3.0;
    const double positionScale = differences.cwiseAbs().maxCoeff() + torqueAt(s.q).cwiseAbs().maxCoeff();
    EXPECT_LE((byPosition - differences).cwiseAbs().maxCoeff(), 1e-8 * positionScale) << m.name() << " ∂τ/∂q";
  });
}

// The EKF's one-pass forward dynamics with derivatives (closed forms on the base-frame composites) against the
// independent paths: q̈ against the articulated-body algorithm (compared as M q̈, 1e-12 of the torque), M against
// the CRBA of computeTerms (the same sums: 1e-12), ∂τ/∂q̇ against 2N + V from the terms and both against the
// joint-frame tangent recursions above, at the q̈ it computed: each the same derivative by another route, bounded at
// 1e-12 of the matrix's scale (measured below 1e-13), where a wrong or missing term is of the order of the others.
TEST(ChainFastPaths, ForwardDynamicsDerivativesEqualTheRecursionsAndTheAba) {
  onEveryChainState([](const SerialChainDynamics& m, DynamicsData& data, const RandomState& s) {
    const int n = m.dof();
    m.computeTerms(s.q, s.qd, data);
    const Vector torque = data.bias + data.mass * s.a;  // then q̈ = a
    SerialChainData workspace(m.chain());
    Matrix factor(n, n), byPosition(n, n), byVelocity(n, n);
    Vector acceleration(n);
    ASSERT_TRUE(computeForwardDynamicsDerivatives(m, workspace, s.q, s.qd, torque, factor, acceleration, byPosition,
                                                  byVelocity))
        << m.name();
    const Matrix lower = factor.triangularView<Eigen::Lower>();
    const Matrix upper = factor.triangularView<Eigen::StrictlyUpper>();
    const double massScale = data.mass.cwiseAbs().maxCoeff();
    EXPECT_LE((Matrix(lower * lower.transpose()) - data.mass).cwiseAbs().maxCoeff(), 1e-12 * massScale) << m.name();
    EXPECT_LE((upper - Matrix(data.mass.triangularView<Eigen::StrictlyUpper>())).cwiseAbs().maxCoeff(),
              1e-12 * massScale)
        << m.name() << " M in the upper triangle";
    DynamicsData aba(n);
    m.forwardDynamics(s.q, s.qd, torque, aba);
    expectClose(data.mass * acceleration, data.mass * aba.acceleration, torque.cwiseAbs().maxCoeff(),
                m.name() + " M q̈");
    Matrix expectedVelocity = 2.0 * data.coriolis;
    Vector two = Vector::Constant(n, 2.0), one = Vector::Ones(n), f2(n), f1(n);
    m.friction(two, f2);
    m.friction(one, f1);
    expectedVelocity.diagonal() += f2 - f1;
    EXPECT_LE((byVelocity - expectedVelocity).cwiseAbs().maxCoeff(),
              1e-12 * (expectedVelocity.cwiseAbs().maxCoeff() + massScale))
        << m.name() << " ∂τ/∂q̇";
    SerialChainData other(m.chain());
    Matrix recursionPosition(n, n), recursionVelocity(n, n);
    computeInverseDynamicsDerivatives(m, other, s.q, s.qd, acceleration, recursionPosition, recursionVelocity);
    const double positionScale = recursionPosition.cwiseAbs().maxCoeff() + torque.cwiseAbs().maxCoeff();
    EXPECT_LE((byPosition - recursionPosition).cwiseAbs().maxCoeff(), 1e-12 * positionScale)
        << m.name() << " ∂τ/∂q\n" << byPosition << "\n" << recursionPosition;
    EXPECT_LE((byVelocity - recursionVelocity).cwiseAbs().maxCoeff(),
              1e-12 * (recursionVelocity.cwiseAbs().maxCoeff() + massScale))
        << m.name() << " ∂τ/∂q̇ against the recursions";
  });
}

// Drives a controller on the nominal model and returns its torque.
Vector controllerTorque(const std::string& kind, const DynamicsModel& model, const RandomState& s, double time) {
  auto controller = makeController(kind, model.dof());
  controller->reset(model);
  TrajectorySample desired(model.dof());
  desired.position = s.q + 0.1 * s.b;
  desired.velocity = s.b;
  desired.acceleration = s.a;
  Vector state = Vector::Zero(controller->stateSize()), derivative = Vector::Zero(controller->stateSize());
  controller->initialState(state);
  const ControlInput input{time, s.q, s.qd, desired, state};
  Vector torque(model.dof());
  controller->compute(input, torque, derivative);
  return torque;
}

TEST(ChainFastPaths, TwoLinkClosedFormKeepsTheOldArithmeticBitForBit) {
  // The CTC, hybrid and SMC laws on the 2-link arm (2.30) went through computeTerms and still do, in the same order.
  const TwoLinkArm arm;
  DynamicsData data(2);
  std::mt19937_64 random(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int i = 0; i < 20; ++i) {
    RandomState s{Vector(2), Vector(2), Vector(2), Vector(2)};
    for (int j = 0; j < 2; ++j) {
      s.q[j] = normal(random), s.qd[j] = normal(random), s.a[j] = 5.0 * normal(random), s.b[j] = normal(random);
    }
    arm.computeTerms(s.q, s.qd, data);
    const Vector desired = s.q + 0.1 * s.b;  // as controllerTorque sets q_d
    const Vector e = desired - s.q, de = s.b - s.qd;
    // CTC with its defaults kp = 25, kd = 10 (2.35), (2.39), in the old order: bias, then + M τ'.
    Vector servo(2), old(2);
    for (int j = 0; j < 2; ++j) servo[j] = s.a[j] + 25.0 * e[j] + 10.0 * de[j];
    for (int r = 0; r < 2; ++r) old[r] = data.bias[r] + (data.mass(r, 0) * servo[0] + data.mass(r, 1) * servo[1]);
    const Vector ctc = controllerTorque("ctc", arm, s, 0.0);
    EXPECT_EQ(ctc[0], old[0]);
    EXPECT_EQ(ctc[1], old[1]);
  }
}

}  // namespace
}  // namespace armlab
