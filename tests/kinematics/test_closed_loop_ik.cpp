// Closed-loop IK of thesis chapter 3 (issue 4): references, the fuzzy PD loop, SMC+PD through the SCARA
// singularity, the Novakovic law, and input checks. Horizons are kept short so each test stays quick.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "armlab/ik/closed_loop_ik.hpp"
#include "armlab/kinematics/models.hpp"
#include "armlab/util/error.hpp"

namespace armlab {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(ScaraReference, MatchesPrintedFormulasAndItsOwnDerivatives) {
  const ScaraParameters parameters;
  const KinematicChain chain = makeScara(parameters);
  const auto nonsingular = makeScaraTrajectory349(parameters);
  const auto singular = makeScaraTrajectory356(parameters);
  Vector x(4), v(4), a(4), xp(4), vp(4), ap(4), xm(4), vm(4), am(4);
  for (double t : {0.0, 0.37, 1.9, 4.2, 6.0}) {
    nonsingular->evaluate(t, x, v, a);
    // (3.49)–(3.51) as printed.
    EXPECT_NEAR(x[0], std::cos(kPi / 3 + 0.1 * std::sin(7 * t)) + std::cos(kPi / 2 + 0.1 * std::sin(7 * t) + 0.1 * std::cos(t)), 1e-14);
    EXPECT_NEAR(x[1], std::sin(kPi / 3 + 0.1 * std::sin(7 * t)) + std::sin(kPi / 2 + 0.1 * std::sin(7 * t) + 0.1 * std::cos(t)), 1e-14);
    EXPECT_NEAR(x[2], 1 + 0.1 * t, 1e-14);
    singular->evaluate(t, x, v, a);
    // (3.56)–(3.58) as printed.
    EXPECT_NEAR(x[0], std::cos(kPi / 3 + 0.1 * std::sin(7 * t)) + std::cos(kPi / 2 + 0.1 * std::sin(7 * t) - kPi / 6 * std::cos(t)), 1e-14);
    EXPECT_NEAR(x[2], 1 + 1.1 * t, 1e-14);
    for (const auto* reference : {nonsingular.get(), singular.get()}) {
      const double h = 1e-5;
      reference->evaluate(t, x, v, a);
      reference->evaluate(t + h, xp, vp, ap);
      reference->evaluate(t - h, xm, vm, am);
      EXPECT_LT(((xp - xm) / (2 * h) - v).norm(), 1e-8);
      EXPECT_LT(((vp - vm) / (2 * h) - a).norm(), 1e-7);
      // The joint reference reproduces the Cartesian one through the FK (E9, E10 included).
      const Vector q = *reference->referenceJoints(t);
      const Eigen::Isometry3d pose = forwardKinematics(chain, q);
      EXPECT_LT((pose.translation() - x.head<3>()).norm(), 1e-13);
      EXPECT_NEAR(std::remainder(rollPitchYaw(pose.linear())[2] - x[3], 2 * kPi), 0.0, 1e-13);
    }
  }
}

TEST(ScaraReference, SingularInstantsAreTwoKPiNotThePrintedTimes) {
  // thesis E12: θ2_d = (π/6)(1 − cos t) vanishes at t = 2kπ, not at 0.1, 2.1, 4.2, 6.15 s.
  const auto singular = makeScaraTrajectory356();
  for (double t : {0.0, 2 * kPi}) EXPECT_NEAR((*singular->referenceJoints(t))[1], 0.0, 1e-15);
  for (double t : {2.1, 4.2, 6.15}) EXPECT_GT((*singular->referenceJoints(t))[1], 1e-3) << "t = " << t;
}

// §3.2.1: the 2-link arm from q0 = (0.5, 0.5) (C5) to the point (−0.5, 0.8) with the fuzzy PD loop.
ClosedLoopRun fuzzyTwoLinkRun(double duration, double step, double recordInterval) {
  const auto reference = makeCartesianSetpoint({TaskAxis::x, TaskAxis::y}, (Vector(2) << -0.5, 0.8).finished());
  ClosedLoopOptions options;
  options.method = ClosedLoopMethod::fuzzy_pd;
  options.duration = duration;
  options.step = step;
  options.recordInterval = recordInterval;
  return runClosedLoopIk(makePlanarTwoLink(), *reference, (Vector(2) << 0.5, 0.5).finished(), options);
}

TEST(FuzzyPdIk, TwoLinkReachesThePointOfSection321) {
  const KinematicChain chain = makePlanarTwoLink();
  const ClosedLoopRun run = fuzzyTwoLinkRun(10.0, 1e-3, 1e-2);
  ASSERT_TRUE(run.completed) << run.message;
  EXPECT_LT(run.error.back().norm(), 1e-4);
  EXPECT_TRUE(std::isfinite(run.timeToConverge));
  const Eigen::Vector3d reached = forwardKinematics(chain, run.q.back()).translation();
  EXPECT_LT((reached.head<2>() - Eigen::Vector2d(-0.5, 0.8)).norm(), 1e-4);
  // The error never grows: the loop is a monotone descent on each axis from this start.
  for (std::size_t k = 1; k < run.error.size(); ++k) EXPECT_LE(run.error[k].norm(), run.error[k - 1].norm() + 1e-9);
}

TEST(FuzzyPdIk, RecordedJointRatesAreTheMotionOfTheArm) {
  // The recorded q̇ (the rate from the solved algebraic loop of C5) must be the rate the arm actually moves at:
  // x(t + h) − x(t) ≈ J q̇ h.
  const KinematicChain chain = makePlanarTwoLink();
  const ClosedLoopRun run = fuzzyTwoLinkRun(0.5, 1e-4, 1e-4);
  for (std::size_t k = 0; k + 1 < run.time.size(); k += 500) {
    const Vector rate = (run.x[k + 1] - run.x[k]) / 1e-4;
    const Matrix jacobian = geometricJacobian(chain, run.q[k]).topRows(2);
    EXPECT_LT((rate - jacobian * run.qDot[k]).norm(), 1e-2 * (1 + rate.norm()));
  }
}

ClosedLoopOptions smcOptions(double start, double duration) {
  ClosedLoopOptions options;
  options.method = ClosedLoopMethod::smc_pd;
  options.startTime = start;
  options.duration = duration;
  options.step = 5e-6;  // C6: RK4 needs ≈ 5 µs
  options.recordInterval = 1e-3;
  return options;
}

TEST(SmcPdIk, PassesTheScaraSingularityWithBoundedJointRates) {
  // Window around the singular instant t = 2π of (3.56)–(3.58), starting on the trajectory at rest.
  const KinematicChain chain = makeScara();
  const auto reference = makeScaraTrajectory356();
  const double start = 2 * kPi - 0.4;
  const ClosedLoopRun run = runClosedLoopIk(chain, *reference, *reference->referenceJoints(start), smcOptions(start, 0.8));
  ASSERT_TRUE(run.completed) << run.message;
  EXPECT_LT(run.minSmallestSingularValue, 1e-3);  // the run really goes through the singularity
  // Thesis §3.3.5 claim: joint rates under 5 rad/s. Sound here because the reference is consistent at the singular
  // instant (ẋ_d stays in the range of J): the reference joint rates are ≤ 0.7 + π/6 rad/s and 1.1 m/s.
  EXPECT_LT(run.maxAbsJointRate.maxCoeff(), 5.0);
  EXPECT_LT(run.maxAbsError.head<3>().maxCoeff(), 5e-3);
}

TEST(SmcPdIk, StartingExactlyAtTheSingularConfiguration) {
  const KinematicChain chain = makeScara();
  const auto reference = makeScaraTrajectory356();
  const ClosedLoopRun run = runClosedLoopIk(chain, *reference, *reference->referenceJoints(0.0), smcOptions(0.0, 0.3));
  ASSERT_TRUE(run.completed) << run.message;
  EXPECT_LT(run.maxAbsJointRate.maxCoeff(), 5.0);
  EXPECT_LT(run.error.back().norm(), 1e-3);
}

TEST(SmcPdIk, RosenbrockAgreesWithSmallStepRk4) {
  // Two integrators of different kind on the stiff loop (C6) must give the same joint path.
  const KinematicChain chain = makeScara();
  const auto reference = makeScaraTrajectory349();
  ClosedLoopOptions rk4 = smcOptions(0.0, 0.3);
  ClosedLoopOptions rosenbrock = rk4;
  rosenbrock.integrator = ClosedLoopIntegrator::rosenbrock2;
  rosenbrock.step = 2e-5;
  const Vector q0 = *reference->referenceJoints(0.0) + (Vector(4) << 0.02, -0.02, 0.01, 0.01).finished();
  const ClosedLoopRun a = runClosedLoopIk(chain, *reference, q0, rk4);
  const ClosedLoopRun b = runClosedLoopIk(chain, *reference, q0, rosenbrock);
  ASSERT_EQ(a.q.size(), b.q.size());
  double worst = 0;
  for (std::size_t k = 0; k < a.q.size(); ++k) worst = std::max(worst, (a.q[k] - b.q[k]).norm());
  EXPECT_LT(worst, 1e-3);
  EXPECT_LT(a.error.back().norm(), 1e-3);  // converged from the offset start
}

TEST(NovakovicIk, ReducesAnInitialOffset) {
  const KinematicChain chain = makeScara();
  const auto reference = makeScaraTrajectory349();
  ClosedLoopOptions options = smcOptions(0.0, 1.0);
  options.method = ClosedLoopMethod::novakovic;
  const Vector q0 = *reference->referenceJoints(0.0) + (Vector(4) << 0.05, -0.05, 0.05, 0.05).finished();
  const ClosedLoopRun run = runClosedLoopIk(chain, *reference, q0, options);
  ASSERT_TRUE(run.completed) << run.message;
  EXPECT_LT(run.error.back().norm(), 0.1 * run.error.front().norm());
}

TEST(ClosedLoopIkInput, RejectsBadOptions) {
  const KinematicChain chain = makeScara();
  const auto reference = makeScaraTrajectory349();
  const Vector q0 = *reference->referenceJoints(0.0);
  ClosedLoopOptions options = smcOptions(0.0, 0.1);
  EXPECT_THROW(runClosedLoopIk(chain, *reference, Vector::Zero(3), options), InputError);
  Vector nan = q0;
  nan[0] = std::nan("");
  EXPECT_THROW(runClosedLoopIk(chain, *reference, nan, options), InputError);
  ClosedLoopOptions negative = options;
  negative.duration = -1;
  EXPECT_THROW(runClosedLoopIk(chain, *reference, q0, negative), InputError);
  ClosedLoopOptions coarseRecord = options;
  coarseRecord.recordInterval = 1e-7;
  EXPECT_THROW(runClosedLoopIk(chain, *reference, q0, coarseRecord), InputError);
  ClosedLoopOptions fuzzyRosenbrock = options;
  fuzzyRosenbrock.method = ClosedLoopMethod::fuzzy_pd;
  fuzzyRosenbrock.integrator = ClosedLoopIntegrator::rosenbrock2;
  EXPECT_THROW(runClosedLoopIk(chain, *reference, q0, fuzzyRosenbrock), InputError);
  EXPECT_THROW(closedLoopMethodFromString("telepathy"), InputError);
  EXPECT_THROW(makeCartesianSetpoint({TaskAxis::x}, Vector::Zero(2)), InputError);
}

}  // namespace
}  // namespace armlab
