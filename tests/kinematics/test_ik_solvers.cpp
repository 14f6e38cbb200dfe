// Point IK solvers (issue 4): FK → IK → FK round trips from random reachable targets (fixed seed), unreachable
// targets, joint limits and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <tuple>

#include "armlab/ik/ik_solver.hpp"
#include "armlab/kinematics/models.hpp"
#include "armlab/util/error.hpp"

namespace armlab {
namespace {

IkOptions optionsFor(const std::string& solver, const KinematicChain& chain) {
  IkOptions options;
  options.weights = chain.naturalTask();
  options.tolerance = 1e-6;
  options.maxIterations = solver == "jacobian_transpose" ? 5000 : (solver == "dls" ? 1000 : 200);
  options.maxAttempts = 50;
  return options;
}

// The achieved pose must match the target on the weighted rows, measured by FK here, not by the solver.
double weightedPoseError(const KinematicChain& chain, const Vector& q, const Eigen::Isometry3d& target) {
  return chain.naturalTask().cwiseProduct(poseError(target, forwardKinematics(chain, q))).norm();
}

class RoundTrip : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(RoundTrip, FkIkFkFromRandomReachableTargets) {
  const auto& [model, solverName] = GetParam();
  const KinematicChain chain = makeKinematicModel(model);
  auto solver = makeIkSolver(solverName, chain, optionsFor(solverName, chain));
  std::mt19937_64 random(123);
  std::uniform_real_distribution<double> perturbation(-0.3, 0.3);
  const bool global = solverName == "lm_restarts";
  const int targets = 100;
  int converged = 0;
  std::map<std::string, int> statuses;
  for (int k = 0; k < targets; ++k) {
    const Vector qTrue = sampleConfiguration(chain, random);
    const Eigen::Isometry3d target = forwardKinematics(chain, qTrue);
    // Local methods start near the answer (±0.3 per joint); the restarting solver from anywhere in the limits.
    Vector guess = global ? sampleConfiguration(chain, random) : Vector(qTrue);
    if (!global) {
      for (int i = 0; i < chain.dof(); ++i) guess[i] += perturbation(random);
    }
    const IkResult result = solver->solve(target, guess);
    ASSERT_TRUE(result.q.allFinite());
    ++statuses[toString(result.status)];
    if (result.status == IkStatus::converged) {
      ++converged;
      EXPECT_LE(weightedPoseError(chain, result.q, target), 1e-6 * (1 + 1e-9));
      EXPECT_TRUE((result.q.array() >= chain.lowerLimits().array() - 1e-12).all());
      EXPECT_TRUE((result.q.array() <= chain.upperLimits().array() + 1e-12).all());
    }
  }
  RecordProperty("converged", converged);
  // Measured with seed 123: 100/100 except for the linear-rate methods, which run out of iterations on poorly
  // conditioned configurations (Jacobian transpose: planar 99, SCARA 93, PUMA 65 at 5000 iterations; fixed-λ DLS:
  // planar 99, PUMA 96 at 1000). The bounds leave a small margin under those; every converged answer is checked.
  int required = 97;
  if (solverName == "jacobian_transpose") required = model == "puma560" ? 60 : 90;
  if (solverName == "dls" && model == "puma560") required = 93;
  std::string histogram;
  for (const auto& [status, count] : statuses) histogram += status + "=" + std::to_string(count) + " ";
  EXPECT_GE(converged, required) << model << " / " << solverName << ": " << histogram;
}

INSTANTIATE_TEST_SUITE_P(IkSolvers, RoundTrip,
                         ::testing::Combine(::testing::Values("planar_2link", "scara", "puma560"),
                                            ::testing::ValuesIn(ikSolverNames())),
                         [](const auto& info) { return std::get<0>(info.param) + "_" + std::get<1>(info.param); });

class EverySolver : public ::testing::TestWithParam<std::string> {};

TEST_P(EverySolver, UnreachableTargetReportsClosestPointWithoutNaN) {
  const KinematicChain chain = makePlanarTwoLink(1.0, 1.0);
  auto solver = makeIkSolver(GetParam(), chain, optionsFor(GetParam(), chain));
  const Eigen::Vector3d target(3.0, 1.0, 0.0);
  Vector guess(2);
  guess << 0.3, 0.4;
  const IkResult result = solver->solvePosition(target, guess);
  EXPECT_EQ(result.status, IkStatus::unreachable) << toString(result.status);
  ASSERT_TRUE(result.q.allFinite());
  EXPECT_TRUE(std::isfinite(result.residual));
  // The closest reachable point is the stretched arm pointing at the target: 2 · target / ‖target‖.
  const Eigen::Vector3d closest = 2.0 * target / target.norm();
  EXPECT_LT((result.achieved.translation() - closest).norm(), 1e-3) << GetParam();
  EXPECT_NEAR(result.residual, target.norm() - 2.0, 1e-3);
}

TEST_P(EverySolver, RejectsBadInput) {
  const KinematicChain chain = makeScara();
  auto solver = makeIkSolver(GetParam(), chain);
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.translation() << std::numeric_limits<double>::quiet_NaN(), 0, 0;
  EXPECT_THROW(solver->solve(target, Vector::Zero(4)), InputError);
  EXPECT_THROW(solver->solve(Eigen::Isometry3d::Identity(), Vector::Zero(3)), InputError);
  Vector nanGuess = Vector::Zero(4);
  nanGuess[0] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(solver->solve(Eigen::Isometry3d::Identity(), nanGuess), InputError);
  IkOptions negative;
  negative.tolerance = -1e-6;
  EXPECT_THROW(makeIkSolver(GetParam(), chain, negative), InputError);
  EXPECT_THROW(solver->setOptions(negative), InputError);
  IkOptions noWeights;
  noWeights.weights.setZero();
  EXPECT_THROW(makeIkSolver(GetParam(), chain, noWeights), InputError);
}

INSTANTIATE_TEST_SUITE_P(IkSolvers, EverySolver, ::testing::ValuesIn(ikSolverNames()));

TEST(IkSolverFactory, RejectsUnknownName) {
  EXPECT_THROW(makeIkSolver("newton_magic", makeScara()), InputError);
}

TEST(Unreachable, InsideTheWorkspaceHoleOfAnUnequalArm) {
  // L1 = 1, L2 = 0.5 cannot reach within 0.5 m of the base: the closest point to (0.2, 0) is (0.5, 0).
  const KinematicChain chain = makePlanarTwoLink(1.0, 0.5);
  IkOptions options;
  options.maxAttempts = 10;
  auto solver = makeIkSolver("lm_restarts", chain, options);
  Vector guess(2);
  guess << 0.2, 2.0;
  const IkResult result = solver->solvePosition(Eigen::Vector3d(0.2, 0, 0), guess);
  EXPECT_EQ(result.status, IkStatus::unreachable) << toString(result.status);
  EXPECT_LT((result.achieved.translation() - Eigen::Vector3d(0.5, 0, 0)).norm(), 1e-6);
}

TEST(Unreachable, BeyondTheScaraStrokeStopsAtTheLimit) {
  const ScaraParameters parameters;
  const KinematicChain chain = makeScara(parameters);
  auto solver = makeIkSolver("lm", chain);
  Eigen::Isometry3d target = forwardKinematics(chain, (Vector(4) << 0.3, 1.0, 2.0, 0.1).finished());
  const Eigen::Vector3d xy = target.translation();
  target.translation().z() = 20.0;  // z beyond L12 + strokeMax − L4 = 14.1
  const IkResult result = solver->solve(target, Vector::Zero(4));
  EXPECT_EQ(result.status, IkStatus::unreachable) << toString(result.status);
  EXPECT_NEAR(result.q[2], parameters.strokeMax, 1e-12);
  EXPECT_NEAR(result.achieved.translation().z(), parameters.l12 + parameters.strokeMax - parameters.l4, 1e-9);
  EXPECT_LT((result.achieved.translation().head<2>() - xy.head<2>()).norm(), 1e-6);
}

TEST(Singular, StretchedStartWithTheTargetInsideIsSingularNotUnreachable) {
  // At q = (0, 0) the radial direction is lost and Jᵀe = 0 for a target on the x axis inside the workspace: a
  // saddle, not the closest point. One attempt reports `singular`; the restarts then solve it.
  const KinematicChain chain = makePlanarTwoLink();
  const Eigen::Vector3d target(1.5, 0.0, 0.0);
  for (const std::string name : {"lm", "dls", "pseudo_inverse", "jacobian_transpose"}) {
    const IkResult single = makeIkSolver(name, chain)->solvePosition(target, Vector::Zero(2));
    EXPECT_EQ(single.status, IkStatus::singular) << name << ": " << toString(single.status);
    EXPECT_TRUE(single.q.allFinite());
  }
  const IkResult restarted = makeIkSolver("lm_restarts", chain)->solvePosition(target, Vector::Zero(2));
  EXPECT_EQ(restarted.status, IkStatus::converged);
  EXPECT_LT((restarted.achieved.translation() - target).norm(), 1e-6);
}

TEST(JointLimits, SolutionOnlyOutsideTheLimitsIsReportedAsJointLimit) {
  // Planar arm with q2 restricted to [0.5, 1.0]: the straight arm (q2 = 0) is the only way to reach (2, 0).
  std::vector<DhJoint> joints = makePlanarTwoLink().joints();
  joints[1].lowerLimit = 0.5;
  joints[1].upperLimit = 1.0;
  const KinematicChain chain("limited", joints, makePlanarTwoLink().naturalTask());
  auto solver = makeIkSolver("lm", chain);
  const IkResult result = solver->solvePosition(Eigen::Vector3d(1.99, 0.0, 0.0), Vector::Zero(2));
  EXPECT_EQ(result.status, IkStatus::joint_limit) << toString(result.status);
  ASSERT_TRUE(result.q.allFinite());
}

TEST(PseudoInverse, FullPoseOnTheScaraTreatsTheLockedRotationsAsZeroError) {
  // The SCARA cannot roll or pitch, but targets made by its own FK have zero error there: a full-pose solve must
  // still converge (E5: the SVD pseudo-inverse of the rank-4 6×4 Jacobian).
  const KinematicChain chain = makeScara();
  auto solver = makeIkSolver("pseudo_inverse", chain);
  const Vector qTrue = (Vector(4) << 0.4, 1.1, 0.7, -0.5).finished();
  const IkResult result = solver->solve(forwardKinematics(chain, qTrue), (Vector(4) << 0.2, 0.9, 0.5, 0.0).finished());
  EXPECT_EQ(result.status, IkStatus::converged);
  EXPECT_LT(poseError(forwardKinematics(chain, qTrue), forwardKinematics(chain, result.q)).norm(), 1e-6);
}

}  // namespace
}  // namespace armlab
