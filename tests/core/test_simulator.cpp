// The simulator: time grid, integrator order (energy drift ∝ dt⁴), sampled vs continuous control, divergence.
#include <gtest/gtest.h>

#include <cmath>

#include "armlab/metrics/metrics.hpp"
#include "armlab/util/error.hpp"
#include "support.hpp"

namespace armlab {
namespace {

using testing::twoLinkSetup;

TwoLinkLumpedParameters frictionless() {
  TwoLinkLumpedParameters p;
  p.viscous[0] = p.viscous[1] = 0.0;
  p.coulomb[0] = p.coulomb[1] = 0.0;
  return p;
}

// Total energy drift of the unforced, frictionless arm swinging under gravity for 5 s.
double energyDrift(double dt) {
  auto setup = twoLinkSetup("pid", nullptr, {}, true, frictionless());
  setup.controller->parameters().setGroup("kp", 0.0);
  setup.controller->parameters().setGroup("kd", 0.0);
  setup.controller->parameters().setGroup("ki", 0.0);
  setup.initialPosition = Eigen::Vector2d(0.3, 0.5);
  setup.config.step = dt;
  setup.config.duration = 5.0;
  const TwoLinkArm arm(frictionless(), true);
  Simulator simulator(std::move(setup));
  const auto energy = [&] {
    return arm.kineticEnergy(simulator.position(), simulator.velocity()) + arm.potentialEnergy(simulator.position());
  };
  const double initial = energy();
  double drift = 0.0;
  while (simulator.step() == SimulationStatus::Running) drift = std::max(drift, std::abs(energy() - initial));
  drift = std::max(drift, std::abs(energy() - initial));
  EXPECT_EQ(simulator.status(), SimulationStatus::Finished);
  return drift;
}

TEST(Simulator, EnergyDriftOfRk4ShrinksLikeDtToTheFourth) {
  const double coarse = energyDrift(4e-3), fine = energyDrift(2e-3);
  EXPECT_LT(coarse, 1e-2);
  const double ratio = coarse / fine;
  EXPECT_GT(ratio, 10.0) << "coarse " << coarse << " fine " << fine;  // 2⁴ = 16 for a fourth-order method
  EXPECT_LT(ratio, 24.0) << "coarse " << coarse << " fine " << fine;
}

// One step by hand: q̈₀ from the plant at (q₀, q̇₀, τ₀), the velocity first, the position with the new velocity, the
// controller's state (the PID integral) by forward Euler; τ₀ is the recorded first row's torque.
TEST(Simulator, SemiImplicitEulerStepIsVelocityFirstThenPosition) {
  auto setup = twoLinkSetup("pid");
  setup.config.scheme = IntegratorScheme::SemiImplicitEuler;
  setup.initialPosition = Eigen::Vector2d(0.3, -0.2);
  setup.initialVelocity = Eigen::Vector2d(0.5, 0.1);
  const TwoLinkArm plant{TwoLinkLumpedParameters{}, true};
  const double dt = setup.config.step;
  Simulator simulator(std::move(setup));
  const Vector q0 = simulator.position(), qd0 = simulator.velocity(), xc0 = simulator.controllerState();
  const Vector e0 = simulator.desired().position - q0;
  ASSERT_EQ(simulator.step(), SimulationStatus::Running);
  const Recording& r = simulator.recording();
  const Vector tau0 = Eigen::Vector2d(r.column(r.torqueColumn(0)).values[0], r.column(r.torqueColumn(1)).values[0]);
  DynamicsData data(2);
  plant.forwardDynamics(q0, qd0, tau0, data);
  const Vector qd1 = qd0 + dt * data.acceleration;
  EXPECT_EQ(Vector(simulator.velocity()), qd1);
  EXPECT_EQ(Vector(simulator.position()), Vector(q0 + dt * qd1));
  ASSERT_EQ(simulator.controllerState().size(), 2);
  EXPECT_DOUBLE_EQ(simulator.controllerState()[0], xc0[0] + dt * e0[0]);  // ẋ_c = e for the PID integral
}

// Its global error is first order: against a fine RK4 reference, halving dt halves the error of a PID run (with its
// integral state) on a 10 % heavier plant; and a 1 kHz digital controller (sampled at the step) is the continuous
// Euler run bit for bit, since Euler evaluates the law once per step at the step's start either way (all rows but
// the last: the continuous run records the law at t_N, the sampled one the torque it held).
TEST(Simulator, SemiImplicitEulerConvergesAtFirstOrderAndIsItsOwnSampledMode) {
  auto finalState = [](IntegratorScheme scheme, double dt, ControllerMode mode) {
    ModelUncertainty heavier;
    heavier.massPercent = 10.0;
    auto setup = twoLinkSetup("pid", {}, heavier);
    setup.config.scheme = scheme;
    setup.config.step = dt;
    setup.config.duration = 2.0;
    setup.config.controllerMode = mode;
    setup.config.controlPeriod = dt;
    Simulator simulator(std::move(setup));
    EXPECT_EQ(simulator.run(), SimulationStatus::Finished);
    Vector x(simulator.position().size() * 2 + simulator.controllerState().size());
    x << simulator.position(), simulator.velocity(), simulator.controllerState();
    return std::pair{x, std::move(simulator.recording())};
  };
  const auto euler = IntegratorScheme::SemiImplicitEuler;
  const Vector reference = finalState(IntegratorScheme::RungeKutta4, 1e-4, ControllerMode::Continuous).first;
  const auto coarse = finalState(euler, 2e-3, ControllerMode::Continuous);
  const auto fine = finalState(euler, 1e-3, ControllerMode::Continuous);
  const double ratio = (coarse.first - reference).norm() / (fine.first - reference).norm();
  EXPECT_GT(ratio, 1.6) << ratio;
  EXPECT_LT(ratio, 2.5) << ratio;
  const auto sampled = finalState(euler, 1e-3, ControllerMode::Sampled);
  EXPECT_EQ(sampled.first, fine.first);
  for (int c = 0; c < fine.second.columnCount(); ++c) {
    auto withoutLastRow = [c](const Recording& r) {
      const auto& values = r.column(c).values;
      return std::vector<double>(values.begin(), values.end() - 1);
    };
    EXPECT_EQ(withoutLastRow(sampled.second), withoutLastRow(fine.second)) << fine.second.column(c).name;
  }
}

TEST(Simulator, TimesAreMultiplesOfTheStep) {
  auto setup = twoLinkSetup("ctc");
  setup.config.step = 0.1;
  setup.config.duration = 100.0;
  setup.config.recordEvery = 7;
  Simulator simulator(std::move(setup));
  ASSERT_EQ(simulator.run(), SimulationStatus::Finished);
  const auto& t = simulator.recording().column(Recording::kTime).values;
  for (std::size_t r = 0; r + 1 < t.size(); ++r) EXPECT_EQ(t[r], static_cast<double>(7 * r) * 0.1);
  EXPECT_EQ(t.back(), 1000 * 0.1);
}

TEST(Simulator, ComputedTorqueOnTheExactModelTracksToIntegrationPrecision) {
  auto setup = twoLinkSetup("ctc");
  testing::startOnTrajectory(setup);
  setup.config.duration = 10.0;
  Simulator simulator(std::move(setup));
  ASSERT_EQ(simulator.run(), SimulationStatus::Finished);
  const Recording& r = simulator.recording();
  EXPECT_LT(testing::maxAbsColumn(r, r.errorColumn(0)), 1e-9);
  EXPECT_LT(testing::maxAbsColumn(r, r.errorColumn(1)), 1e-9);
}

TEST(Simulator, DormandPrinceAgreesWithRk4) {
  auto rk4 = twoLinkSetup("ctc");
  auto dopri = twoLinkSetup("ctc");
  dopri.config.scheme = IntegratorScheme::DormandPrince45;
  dopri.config.relativeTolerance = 1e-10;
  dopri.config.absoluteTolerance = 1e-12;
  rk4.config.duration = dopri.config.duration = 3.0;
  Simulator a(std::move(rk4)), b(std::move(dopri));
  ASSERT_EQ(a.run(), SimulationStatus::Finished);
  ASSERT_EQ(b.run(), SimulationStatus::Finished) << b.message();
  EXPECT_LT((a.position() - b.position()).norm(), 1e-7);
  EXPECT_LT((a.velocity() - b.velocity()).norm(), 1e-6);
}

TEST(Simulator, SampledControllerHoldsItsTorqueOverThePeriod) {
  auto setup = twoLinkSetup("ctc");
  setup.config.controllerMode = ControllerMode::Sampled;
  setup.config.controlPeriod = 0.005;
  setup.config.duration = 1.0;
  Simulator simulator(std::move(setup));
  ASSERT_EQ(simulator.run(), SimulationStatus::Finished);
  const auto& tau = simulator.recording().column(simulator.recording().torqueColumn(0)).values;
  for (std::size_t r = 0; r + 1 < tau.size() - 1; ++r) {
    if ((r + 1) % 5 != 0) {
      EXPECT_EQ(tau[r + 1], tau[r]) << "row " << r;
    }
  }
  EXPECT_NE(tau[5], tau[4]);
  // A 5 ms zero-order hold still tracks (the closed-loop bandwidth is ~5 rad/s).
  const RunMetrics metrics = computeMetrics(simulator.recording());
  EXPECT_LT(metrics.joints[0].maxErrorAfterSettling, 0.05);
}

// (4.103) evaluated afresh at every point, as the grid sampler did in sampled mode before it stepped over the
// points it skips (Trajectory's default sampler: no rotation).
class EvaluatedAtEveryPoint final : public Trajectory {
 public:
  EvaluatedAtEveryPoint() : inner_(makeThesisTrajectory4103()) {}
  int dof() const override { return inner_->dof(); }
  std::string description() const override { return inner_->description(); }
  void evaluate(double t, TrajectorySample& sample) const override { inner_->evaluate(t, sample); }
  std::unique_ptr<Trajectory> clone() const override { return std::make_unique<EvaluatedAtEveryPoint>(); }

 private:
  std::unique_ptr<Trajectory> inner_;
};

Recording sampledCtcRun(std::unique_ptr<Trajectory> trajectory, ControllerMode mode, double period) {
  auto setup = twoLinkSetup("ctc", std::move(trajectory));
  setup.config.controllerMode = mode;
  setup.config.controlPeriod = period;
  setup.config.duration = 10.0;
  Simulator simulator(std::move(setup));
  EXPECT_EQ(simulator.run(), SimulationStatus::Finished);
  return std::move(simulator.recording());
}

TEST(Simulator, SampledModeSeesTheEveryStageRunsDesiredMotionBitForBit) {
  // The sampled run asks the half-step grid for the step points only; it must get what the every-stage run does.
  const Recording continuous = sampledCtcRun(makeThesisTrajectory4103(), ControllerMode::Continuous, 1e-3);
  for (double period : {1e-3, 4e-3}) {
    const Recording sampled = sampledCtcRun(makeThesisTrajectory4103(), ControllerMode::Sampled, period);
    ASSERT_EQ(sampled.rowCount(), continuous.rowCount());
    for (int j = 0; j < 2; ++j)
      for (int column : {sampled.desiredPositionColumn(j), sampled.desiredVelocityColumn(j)})
        EXPECT_EQ(sampled.column(column).values, continuous.column(column).values) << sampled.column(column).name;
  }
}

TEST(Simulator, SampledModeMovesOnlyByTheRotatedSamplesRounding) {
  // Sampled mode used to evaluate (4.103) afresh at each step point (the grid sampler treated a step of two
  // half-steps as a jump); it now rotates the phases as the every-stage run does. The two differ by the rotation's
  // rounding, a few ulps of the angle (TrajectoryGridSampler tests), and the closed loop carries that through:
  // every recorded column within 1e-12 of its own largest value, over 10 s.
  for (double period : {1e-3, 4e-3}) {
    const Recording rotated = sampledCtcRun(makeThesisTrajectory4103(), ControllerMode::Sampled, period);
    const Recording evaluated = sampledCtcRun(std::make_unique<EvaluatedAtEveryPoint>(), ControllerMode::Sampled, period);
    ASSERT_EQ(rotated.rowCount(), evaluated.rowCount());
    double worst = 0.0;
    bool anyDifferent = false;
    for (int c = 0; c < rotated.columnCount(); ++c) {
      const auto& a = rotated.column(c).values;
      const auto& b = evaluated.column(c).values;
      const double scale = std::max(testing::maxAbsColumn(evaluated, c), 1e-300);
      for (std::size_t r = 0; r < a.size(); ++r) {
        worst = std::max(worst, std::abs(a[r] - b[r]) / scale);
        anyDifferent = anyDifferent || a[r] != b[r];
      }
    }
    EXPECT_LT(worst, 1e-12) << "period " << period;
    EXPECT_TRUE(anyDifferent) << "the two samplers should round differently";  // else this test checks nothing
  }
}

TEST(Simulator, SampledIntegratorStateUsesTheControlPeriod) {
  // PID integral in sampled mode: a forward-Euler sum of e over the control instants.
  auto setup = twoLinkSetup("pid", makeSetpointTrajectory(Eigen::Vector2d(0.5, 0.0)), {}, false);
  setup.controller->parameters().setGroup("kp", 0.0);
  setup.controller->parameters().setGroup("kd", 0.0);
  setup.controller->parameters().setGroup("ki", 0.0);
  setup.config.controllerMode = ControllerMode::Sampled;
  setup.config.controlPeriod = 0.01;
  setup.config.duration = 0.1;
  Simulator simulator(std::move(setup));
  ASSERT_EQ(simulator.run(), SimulationStatus::Finished);
  // Zero torque and the arm at rest with e1 = 0.5 constant: ∫e = 10 samples × 0.01 s × 0.5.
  EXPECT_NEAR(simulator.controllerState()[0], 0.05, 1e-12);
}

// position(), velocity() and desired() are views of the integrated state and the last grid sample (issue 16), not
// copies: before each step they must be the state and the desired motion that the step records for its start time,
// bit for bit, in continuous and sampled mode, and with a noisy feedback (the controller's bound input then reads
// the measured vectors, which must not leak into the state).
TEST(Simulator, AccessorsAreTheStateTheNextStepRecords) {
  for (const bool sampled : {false, true}) {
    auto setup = twoLinkSetup("ctc");
    setup.config.duration = 0.5;
    if (sampled) {
      setup.config.controllerMode = ControllerMode::Sampled;
      setup.config.controlPeriod = 0.004;
    }
    setup.positionNoise = UniformNoise(7, 0.01);
    Simulator simulator(std::move(setup));
    const Recording& r = simulator.recording();
    std::size_t row = 0;
    while (simulator.status() == SimulationStatus::Running) {
      const Vector q = simulator.position(), qd = simulator.velocity();
      const TrajectorySample desired = simulator.desired();
      simulator.step();
      ASSERT_GT(r.rowCount(), row);
      for (int j = 0; j < 2; ++j) {
        EXPECT_EQ(r.column(r.positionColumn(j)).values[row], q[j]) << row;
        EXPECT_EQ(r.column(r.velocityColumn(j)).values[row], qd[j]) << row;
        EXPECT_EQ(r.column(r.desiredPositionColumn(j)).values[row], desired.position[j]) << row;
        EXPECT_EQ(r.column(r.desiredVelocityColumn(j)).values[row], desired.velocity[j]) << row;
      }
      ++row;
    }
    EXPECT_EQ(simulator.status(), SimulationStatus::Finished) << simulator.message();
  }
}

TEST(Simulator, DivergenceStopsTheRunNamingTimeAndJoint) {
  auto setup = twoLinkSetup("ctc");
  // A sampled CTC with gains far above the Nyquist-stable range of a 20 ms hold diverges.
  setup.controller->parameters().setGroup("kp", 1e5);
  setup.controller->parameters().setGroup("kd", 1e3);
  setup.config.controllerMode = ControllerMode::Sampled;
  setup.config.controlPeriod = 0.02;
  setup.config.stateBound = 1e3;
  Simulator simulator(std::move(setup));
  EXPECT_EQ(simulator.run(), SimulationStatus::Diverged);
  EXPECT_NE(simulator.message().find("diverged at t = "), std::string::npos) << simulator.message();
  EXPECT_NE(simulator.message().find("joint"), std::string::npos) << simulator.message();
  EXPECT_LT(simulator.time(), 10.0);
  // Everything recorded before the divergence is kept.
  EXPECT_GT(simulator.recording().rowCount(), 0u);
}

TEST(Simulator, RejectsBadSettings) {
  auto badStep = twoLinkSetup("ctc");
  badStep.config.step = 0.0;
  EXPECT_THROW(Simulator{std::move(badStep)}, InputError);
  auto badDuration = twoLinkSetup("ctc");
  badDuration.config.duration = -1.0;
  EXPECT_THROW(Simulator{std::move(badDuration)}, InputError);
  auto badPeriod = twoLinkSetup("ctc");
  badPeriod.config.controllerMode = ControllerMode::Sampled;
  badPeriod.config.controlPeriod = 0.0015;
  EXPECT_THROW(Simulator{std::move(badPeriod)}, InputError);
  auto badInitial = twoLinkSetup("ctc");
  badInitial.initialPosition = Eigen::Vector2d(std::nan(""), 0.0);
  EXPECT_THROW(Simulator{std::move(badInitial)}, InputError);
}

TEST(Simulator, GainChangeBetweenStepsActsOnTheNextStep) {
  auto setup = twoLinkSetup("psmc", nullptr, {}, false);
  setup.config.duration = 2.0;
  Simulator simulator(std::move(setup));
  simulator.advanceTo(1.0);
  const double before = simulator.lastTorque()[0];
  simulator.step();
  const double unchanged = simulator.lastTorque()[0];
  simulator.controller().parameters().set("kp1", 500.0);
  simulator.step();
  const double after = simulator.lastTorque()[0];
  EXPECT_LT(std::abs(unchanged - before), 1.0);
  EXPECT_GT(std::abs(after - unchanged), 1.0);
}

TEST(Simulator, PayloadSwitchesOnAtItsTime) {
  auto setup = twoLinkSetup("ctc", makeSetpointTrajectory(Eigen::Vector2d(0.0, 0.0)));
  ModelUncertainty payload;
  payload.payloadMass = 5.0;
  setup.plantWithPayload = setup.nominal->perturbed(payload);
  setup.payloadTime = 1.0;
  setup.config.duration = 2.0;
  Simulator simulator(std::move(setup));
  simulator.advanceTo(0.99);
  EXPECT_LT(simulator.position().norm(), 1e-9);  // exact model holds the arm before the payload
  simulator.run();
  EXPECT_GT(simulator.position().norm(), 1e-3);  // the unmodelled payload pulls it off the set-point
}

}  // namespace
}  // namespace armlab
