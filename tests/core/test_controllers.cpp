// Controllers: laws checked against properties that can fail (regressor exactness, Lyapunov decrease, feedback sign,
// robustness ordering for sound physical reasons).
#include <gtest/gtest.h>

#include <cmath>

#include "armlab/control/classical_controllers.hpp"
#include "armlab/metrics/metrics.hpp"
#include "armlab/util/error.hpp"
#include "support.hpp"

namespace armlab {
namespace {

using testing::twoLinkSetup;

RunMetrics runAndMeasure(SimulationSetup setup, double duration = 10.0) {
  setup.config.duration = duration;
  Simulator simulator(std::move(setup));
  EXPECT_EQ(simulator.run(), SimulationStatus::Finished) << simulator.message();
  return computeMetrics(simulator.recording());
}

// The laws pass their servo/reference vectors to the model through Refs bound once (RefBoundVector, issue 16): a
// clone must bind its own copy. Were the clone's Ref left on the original's storage, the clone would hand the model
// the original's last servo (here computed at another state), or freed memory once the original is gone.
TEST(Controllers, ClonesPassTheirOwnVectorsToTheModel) {
  const TwoLinkArm model;
  TrajectorySample desired(2);
  desired.position << 0.4, -0.2;
  desired.velocity << 0.3, 0.1;
  desired.acceleration << -1.0, 2.0;
  const Vector qA = Eigen::Vector2d(0.1, 0.2), qdA = Eigen::Vector2d(-0.3, 0.5);
  const Vector qB = Eigen::Vector2d(-0.7, 1.3), qdB = Eigen::Vector2d(0.9, -0.2);
  for (const std::string kind : {"ctc", "smc_sat", "smc_sign", "hybrid"}) {
    auto original = makeController(kind, 2);
    original->reset(model);
    const Vector noState;
    Vector torque(2), unused(0);
    original->compute(ControlInput{0.0, qA, qdA, desired, noState}, torque, unused);
    auto clone = original->clone();
    original.reset();  // the clone must not read the original's storage
    Vector cloneTorque(2), freshTorque(2);
    clone->compute(ControlInput{0.0, qB, qdB, desired, noState}, cloneTorque, unused);
    auto fresh = makeController(kind, 2);
    fresh->reset(model);
    fresh->compute(ControlInput{0.0, qB, qdB, desired, noState}, freshTorque, unused);
    EXPECT_EQ(cloneTorque, freshTorque) << kind;
  }
}

// On the 2-link arm CTC, the hybrid and the sliding-mode laws call the model's closed form with their vectors in
// registers (TwoLinkArm's by-value overloads, issue 16); through any other model they take the virtual call. A model
// that is the same arm behind another type (so the controller cannot see the 2-link arm) must get the same torques
// bit for bit.
class OpaqueTwoLinkArm final : public DynamicsModel {
 public:
  int dof() const override { return 2; }
  std::string name() const override { return "opaque_two_link"; }
  std::unique_ptr<DynamicsModel> clone() const override { return std::make_unique<OpaqueTwoLinkArm>(*this); }
  void massMatrix(ConstVectorRef q, MatrixRef mass) const override { arm_.massMatrix(q, mass); }
  void coriolisMatrix(ConstVectorRef q, ConstVectorRef qd, MatrixRef n) const override { arm_.coriolisMatrix(q, qd, n); }
  void gravity(ConstVectorRef q, VectorRef g) const override { arm_.gravity(q, g); }
  void friction(ConstVectorRef qd, VectorRef f) const override { arm_.friction(qd, f); }
  void inverseDynamics(ConstVectorRef q, ConstVectorRef qd, ConstVectorRef qdd, DynamicsData& data,
                       VectorRef torque) const override {
    arm_.inverseDynamics(q, qd, qdd, data, torque);
  }
  void referenceTorque(ConstVectorRef q, ConstVectorRef qd, ConstVectorRef qdr, ConstVectorRef qddr, DynamicsData& data,
                       VectorRef torque) const override {
    arm_.referenceTorque(q, qd, qdr, qddr, data, torque);
  }
  double potentialEnergy(ConstVectorRef q) const override { return arm_.potentialEnergy(q); }
  std::unique_ptr<DynamicsModel> perturbed(const ModelUncertainty& u) const override { return arm_.perturbed(u); }

 private:
  TwoLinkArm arm_;
};

TEST(Controllers, TheTwoLinkArmsRegisterCallsGiveTheVirtualCallsTorques) {
  const TwoLinkArm arm;
  const OpaqueTwoLinkArm opaque;
  TrajectorySample desired(2);
  int compared = 0;
  for (const std::string kind : {"ctc", "hybrid", "smc_sat", "smc_sign"}) {
    auto direct = makeController(kind, 2), throughVirtual = makeController(kind, 2);
    direct->reset(arm);
    throughVirtual->reset(opaque);
    for (int i = 0; i < 12; ++i) {
      desired.position << 0.3 + 0.05 * i, -0.4 + 0.1 * i;
      desired.velocity << 0.2 - 0.07 * i, 0.6 - 0.02 * i;
      desired.acceleration << -1.0 + 0.3 * i, 2.0 - 0.25 * i;
      const Vector q = Eigen::Vector2d(0.1 * i - 0.5, 1.2 - 0.2 * i), qd = Eigen::Vector2d(0.4 - 0.1 * i, 0.03 * i);
      const Vector noState;
      Vector torque(2), expected(2), unused(0);
      direct->compute(ControlInput{0.0, q, qd, desired, noState}, torque, unused);
      throughVirtual->compute(ControlInput{0.0, q, qd, desired, noState}, expected, unused);
      EXPECT_EQ(torque[0], expected[0]) << kind << ", sample " << i;
      EXPECT_EQ(torque[1], expected[1]) << kind << ", sample " << i;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 48);
}

TEST(AdaptivePdSmc, RegressorTimesTrueParametersIsTheInverseDynamics) {  // E16
  TwoLinkLumpedParameters p;
  p.viscous[1] = 1.7;
  p.coulomb[0] = 0.6;
  const TwoLinkArm arm(p, true);
  Eigen::Matrix<double, 9, 1> theta;
  theta << p.alpha, p.beta, p.epsilon, p.e1, p.e2, p.viscous[0], p.viscous[1], p.coulomb[0], p.coulomb[1];
  Eigen::Matrix<double, 2, 9> y;
  DynamicsData data(2);
  for (int i = 0; i < 20; ++i) {
    const Vector q = Eigen::Vector2d(0.3 * i - 2.0, 1.1 - 0.17 * i);
    const Vector qd = Eigen::Vector2d(0.5 - 0.1 * i, 0.05 * i - 0.4);
    const Vector qdr = Eigen::Vector2d(-0.3 + 0.07 * i, 0.9 - 0.08 * i);
    const Vector qddr = Eigen::Vector2d(2.0 - 0.2 * i, -1.0 + 0.15 * i);
    AdaptivePdSmcController::regressor(q, qd, qdr, qddr, p.g, y);
    arm.computeTerms(q, qd, data);
    const Vector expected = data.mass * qddr + data.coriolis * qdr + data.gravity + data.friction;
    EXPECT_LT((y * theta - expected).norm(), 1e-11) << "sample " << i;
  }
}

TEST(AdaptivePdSmc, LyapunovFunctionNeverIncreasesAndEstimatesStayBounded) {  // (5.9)–(5.24), E16
  // With the plant inside the regressor's structure (all parameters +15 %), V = ½SᵀMS + ½θ̃ᵀL⁻¹θ̃ has
  // V̇ = −Sᵀ kd S ≤ 0, so V(t) ≤ V(0) and |θ̃(t)|² ≤ 2 L V(0).
  ModelUncertainty plus15;
  plus15.massPercent = plus15.viscousPercent = plus15.coulombPercent = 15.0;
  auto setup = twoLinkSetup("adaptive_pdsmc", makeThesisTrajectory525(), plus15);
  setup.config.duration = 5.0;
  setup.config.step = 2e-4;
  const auto plant = setup.plant->clone();
  const auto& truth = static_cast<const TwoLinkArm&>(*plant).lumped();
  Eigen::Matrix<double, 9, 1> theta;
  theta << truth.alpha, truth.beta, truth.epsilon, truth.e1, truth.e2, truth.viscous[0], truth.viscous[1],
      truth.coulomb[0], truth.coulomb[1];
  const double learningRate = setup.controller->parameters().value("L");
  Simulator simulator(std::move(setup));
  ASSERT_EQ(simulator.run(), SimulationStatus::Finished) << simulator.message();
  const Recording& r = simulator.recording();
  const int first = r.firstInternalColumn();
  Matrix mass(2, 2);
  double initialV = -1.0, maxV = 0.0, maxError = 0.0;
  for (std::size_t row = 0; row < r.rowCount(); ++row) {
    Eigen::Matrix<double, 9, 1> estimate;
    for (int i = 0; i < 9; ++i) estimate[i] = r.column(first + i).values[row];
    const Vector s = Eigen::Vector2d(r.column(first + 9).values[row], r.column(first + 10).values[row]);
    const Vector q = Eigen::Vector2d(r.column(r.positionColumn(0)).values[row], r.column(r.positionColumn(1)).values[row]);
    plant->massMatrix(q, mass);
    const double v = 0.5 * s.dot(mass * s) + 0.5 * (estimate - theta).squaredNorm() / learningRate;
    if (initialV < 0) initialV = v;
    maxV = std::max(maxV, v);
    maxError = std::max(maxError, (estimate - theta).norm());
  }
  EXPECT_LE(maxV, initialV * (1.0 + 1e-3));
  EXPECT_LE(maxError, std::sqrt(2.0 * learningRate * initialV) * (1.0 + 1e-3));
}

TEST(ComputedTorque, ExactModelBeatsFifteenPercentHeavierPlant) {
  ModelUncertainty heavier;
  heavier.massPercent = 15.0;
  const RunMetrics exact = runAndMeasure(twoLinkSetup("ctc"));
  const RunMetrics perturbed = runAndMeasure(twoLinkSetup("ctc", nullptr, heavier));
  for (int j = 0; j < 2; ++j) EXPECT_LT(exact.joints[j].iae, perturbed.joints[j].iae) << "joint " << j + 1;
}

TEST(ComputedTorque, GravityCompensationHoldsTheArmStill) {
  // With zero servo gains CTC reduces to τ = G(q) + F(0) at rest: the arm must not move.
  auto setup = twoLinkSetup("ctc", makeSetpointTrajectory(Eigen::Vector2d(0.4, -0.9)));
  setup.controller->parameters().setGroup("kp", 0.0);
  setup.controller->parameters().setGroup("kd", 0.0);
  setup.initialPosition = Eigen::Vector2d(0.4, -0.9);
  setup.config.duration = 5.0;
  Simulator simulator(std::move(setup));
  ASSERT_EQ(simulator.run(), SimulationStatus::Finished);
  EXPECT_LT((simulator.position() - Eigen::Vector2d(0.4, -0.9)).norm(), 1e-12);
}

TEST(Pid, NegativeFeedbackConvergesToASetpoint) {  // E3: e = q_d − q
  auto setup = twoLinkSetup("pid", makeSetpointTrajectory(Eigen::Vector2d(0.5, -0.3)), {}, false);
  const RunMetrics m = runAndMeasure(std::move(setup), 20.0);
  EXPECT_LT(std::abs(m.joints[0].finalError), 1e-3);
  EXPECT_LT(std::abs(m.joints[1].finalError), 1e-3);
}

TEST(Pid, IntegralRemovesTheGravityOffset) {
  auto withIntegral = twoLinkSetup("pid", makeSetpointTrajectory(Eigen::Vector2d(0.5, -0.3)));
  auto withoutIntegral = twoLinkSetup("pid", makeSetpointTrajectory(Eigen::Vector2d(0.5, -0.3)));
  withoutIntegral.controller->parameters().setGroup("ki", 0.0);
  const RunMetrics a = runAndMeasure(std::move(withIntegral), 30.0);
  const RunMetrics b = runAndMeasure(std::move(withoutIntegral), 30.0);
  EXPECT_LT(std::abs(a.joints[0].finalError), 1e-3);
  EXPECT_GT(std::abs(b.joints[0].finalError), 0.1);  // P+D alone leaves G/kp of offset
}

TEST(SlidingMode, SaturationChattersLessThanSignUnderDigitalControl) {
  // A sampled (1 kHz, zero-order hold) controller, as on a real drive: sgn(s) switches ±k every sample once sliding,
  // sat(s/φ) is continuous inside the boundary layer. (In continuous mode RK4's stages average the switching inside
  // each step, as Simulink's ode4 does, so the recorded torque hides it.)
  auto digital = [](const std::string& kind) {
    auto setup = twoLinkSetup(kind, makeThesisTrajectory457(), {}, false);
    setup.config.controllerMode = ControllerMode::Sampled;
    setup.config.controlPeriod = setup.config.step;
    return runAndMeasure(std::move(setup));
  };
  const RunMetrics sign = digital("smc_sign");
  const RunMetrics sat = digital("smc_sat");
  for (int j = 0; j < 2; ++j) EXPECT_GT(sign.joints[j].chattering, 10.0);
  for (int j = 0; j < 2; ++j) EXPECT_LT(sat.joints[j].chattering, sign.joints[j].chattering);
}

TEST(SlidingMode, RejectsBoundedModelErrorWhenGainExceedsTheBound) {  // (2.56)
  // +10 % mass on (4.57) in the plane: the bound |M̃ q̈_r + Ñ q̇_r| is a few N·m, far below k = 55, so after the
  // reaching phase s stays in the boundary layer: |s| ≤ φ, hence |e| ≤ φ/c at steady state.
  ModelUncertainty plus10;
  plus10.massPercent = 10.0;
  auto setup = twoLinkSetup("smc_sat", makeThesisTrajectory457(), plus10, false);
  setup.config.duration = 10.0;
  Simulator simulator(std::move(setup));
  ASSERT_EQ(simulator.run(), SimulationStatus::Finished);
  const Recording& r = simulator.recording();
  const double phiOverC = 0.05 / 5.0;
  EXPECT_LT(testing::maxAbsColumn(r, r.errorColumn(0), 5.0), phiOverC);
  EXPECT_LT(testing::maxAbsColumn(r, r.errorColumn(1), 5.0), phiOverC);
}

TEST(ProportionalSlidingMode, ModelFreeLawTracksInThePlane) {  // (4.4)
  auto setup = twoLinkSetup("psmc", makeThesisTrajectory457(), {}, false);
  setup.config.duration = 10.0;
  Simulator simulator(std::move(setup));
  ASSERT_EQ(simulator.run(), SimulationStatus::Finished);
  MetricsOptions afterReaching;
  afterReaching.settlingTime = 5.0;
  const RunMetrics m = computeMetrics(simulator.recording(), afterReaching);
  EXPECT_LT(m.joints[0].maxErrorAfterSettling, 0.05);
  EXPECT_LT(m.joints[1].maxErrorAfterSettling, 0.05);
}

TEST(ProportionalSlidingMode, ZeroBoundaryLayerIsTheSignFunction) {
  ProportionalSlidingModeController controller(2);
  controller.parameters().set("phi", 0.0);
  controller.parameters().setGroup("kp", 0.0);
  TrajectorySample desired(2);
  desired.position = Eigen::Vector2d(1e-6, -1e-6);
  const Vector q = Vector::Zero(2), qd = Vector::Zero(2), state(0);
  Vector torque(2), derivative(0);
  controller.compute({0.0, q, qd, desired, state}, torque, derivative);
  EXPECT_DOUBLE_EQ(torque[0], 55.0);
  EXPECT_DOUBLE_EQ(torque[1], -55.0);
}

TEST(HybridCtcSmc, RobustTermWithTheCorrectedSignShrinksTheOffsetOfAConstantDisturbance) {  // C8
  // Under a constant τ_d the steady state is M0 kp e + k e = −τ_d: with −kδ (Table 4.1) the offset shrinks as k
  // grows; with the +kδ printed in (4.78) it would grow (and destabilise for k > M0 kp).
  auto offset = [](double k) {
    auto setup = twoLinkSetup("hybrid", makeSetpointTrajectory(Eigen::Vector2d(0.3, 0.2)), {}, false);
    setup.initialPosition = Eigen::Vector2d(0.3, 0.2);
    setup.disturbance = makeExpressionDisturbance({"20", "10"});
    setup.controller->parameters().setGroup("kp", 25.0);
    setup.controller->parameters().setGroup("kv", 25.0);
    setup.controller->parameters().setGroup("k", k);
    setup.config.duration = 20.0;
    Simulator simulator(std::move(setup));
    EXPECT_EQ(simulator.run(), SimulationStatus::Finished);
    return (simulator.position() - Eigen::Vector2d(0.3, 0.2)).norm();
  };
  const double none = offset(0.0), some = offset(50.0), more = offset(500.0);
  EXPECT_GT(none, 1e-3);
  EXPECT_LT(some, none);
  EXPECT_LT(more, some);
}

TEST(Controllers, EveryRegisteredKindRunsOnThePerturbedArm) {
  ModelUncertainty plus15;
  plus15.massPercent = plus15.viscousPercent = 15.0;
  for (const auto& info : controllerKinds()) {
    auto setup = twoLinkSetup(info.kind, makeThesisTrajectory457(), plus15, false);
    setup.disturbance = makeThesisDisturbance459(2);
    setup.config.duration = 10.0;
    Simulator simulator(std::move(setup));
    EXPECT_EQ(simulator.run(), SimulationStatus::Finished) << info.kind << ": " << simulator.message();
    const Recording& r = simulator.recording();
    EXPECT_LT(testing::maxAbsColumn(r, r.errorColumn(0)), 1.0) << info.kind;
    EXPECT_LT(testing::maxAbsColumn(r, r.errorColumn(1)), 1.0) << info.kind;
  }
}

TEST(Controllers, ParametersRejectNaNNegativeAndUnknown) {
  for (const auto& info : controllerKinds()) {
    auto controller = info.create(2);
    const auto& first = controller->parameters().specs().front();
    EXPECT_THROW(controller->parameters().set(first.name, std::nan("")), InputError) << info.kind;
    EXPECT_THROW(controller->parameters().set(first.name, first.minimum - 1.0), InputError) << info.kind;
    EXPECT_THROW(controller->parameters().setGroup("no_such_gain", 1.0), InputError) << info.kind;
    EXPECT_NO_THROW(controller->parameters().set(first.name, first.defaultValue));
  }
  EXPECT_THROW(makeController("no_such_controller", 2), InputError);
  // The adaptive law needs a regressor: the 2-link arm's (2.30) or a general chain's; a 3-joint controller bound to
  // the 2-link arm has neither.
  auto adaptive = makeController("adaptive_pdsmc", 3);
  EXPECT_THROW(adaptive->reset(TwoLinkArm(TwoLinkLumpedParameters{})), InputError);
}

TEST(Controllers, FailedGroupUpdateLeavesValuesUnchanged) {
  auto controller = makeController("ctc", 2);
  EXPECT_THROW(controller->parameters().setGroup("kp", std::vector<double>{30.0, -1.0}), InputError);
  EXPECT_EQ(controller->parameters().value("kp1"), 25.0);
}

}  // namespace
}  // namespace armlab
